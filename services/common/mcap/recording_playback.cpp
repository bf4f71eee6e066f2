#include "services/common/mcap/recording_playback.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace xhmap::mcap {

double ReplayStart(double ready_s) {
  return std::ceil((ready_s + kReplayAlign_s / 2) / kReplayAlign_s) * kReplayAlign_s;
}

std::string FindReplayProblem(const std::string& path, const std::string& topic,
                              const std::string& schema_name) {
  McapReader reader(path);
  McapMessage message;
  std::set<std::string> topics;
  while (reader.Next(message)) {
    const Channel& channel = *message.channel;
    if (channel.topic != topic) {
      topics.insert(channel.topic);
      continue;
    }
    const std::string schema = message.schema != nullptr ? message.schema->name : "";
    if (channel.message_encoding != "cdr" || schema != schema_name) {
      return "'" + path + "': topic '" + topic + "' holds '" + schema + "' in '" +
             channel.message_encoding + "', expected '" + schema_name + "' in 'cdr'";
    }
    return "";
  }
  std::string listed;
  for (const std::string& t : topics) listed += (listed.empty() ? "" : ", ") + t;
  return "'" + path + "' has no message on topic '" + topic + "'" +
         (listed.empty() ? std::string(" (no messages at all)") : " (it has: " + listed + ")") +
         (reader.end() == McapEnd::kTruncated ? "; " + reader.end_detail() : "");
}

RecordingPlayback::RecordingPlayback(const ReplayOptions& options)
    : options_(options), reader_(options.path) {}

bool RecordingPlayback::Next(double now_s, DueMessage& due) {
  for (;;) {
    if (!reader_.Next(message_)) {
      if (reader_.end() == McapEnd::kTruncated && !truncated_) {
        truncated_ = true;
        truncation_ = reader_.end_detail();
      }
      // A pass that found nothing would loop for ever without playing.
      if (!options_.loop || played_this_pass_ == 0) return false;
      reader_.Rewind();
      ++pass_;
      played_this_pass_ = 0;
      have_origin_ = false;
      start_s_ = ReplayStart(now_s);
      continue;
    }
    if (!have_origin_) {
      have_origin_ = true;
      origin_ns_ = message_.log_time;
    }
    if (message_.channel->topic != options_.topic) continue;
    due.message = &message_;
    due.pass = pass_;
    if (options_.rate <= 0.0) {
      due.due_s = start_s_;
    } else {
      // Out of order log times play at once rather than back in time.
      const std::uint64_t since_ns =
          message_.log_time > origin_ns_ ? message_.log_time - origin_ns_ : 0;
      due.due_s = start_s_ + static_cast<double>(since_ns) * 1e-9 / options_.rate;
    }
    ++played_;
    ++played_this_pass_;
    return true;
  }
}

double RecordingPlayback::progress() const {
  const double size = static_cast<double>(reader_.file_size());
  return size > 0 ? std::min(1.0, static_cast<double>(reader_.position()) / size) : 1.0;
}

}  // namespace xhmap::mcap
