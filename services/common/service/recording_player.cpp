#include "services/common/service/recording_player.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>

namespace xhmap::service {

StepInput WaitForStepLine(std::chrono::milliseconds timeout) {
  pollfd input{STDIN_FILENO, POLLIN, 0};
  const int ready = poll(&input, 1, static_cast<int>(timeout.count()));
  if (ready == 0) return StepInput::kNothing;
  if (ready < 0) return errno == EINTR ? StepInput::kNothing : StepInput::kEnd;
  // Byte by byte: what follows the line stays for the next step.
  for (;;) {
    char c = 0;
    const ssize_t n = read(STDIN_FILENO, &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return StepInput::kEnd;
    if (c == '\n') return StepInput::kLine;
  }
}

void AddReplayStatus(const mcap::ReplayOptions& options, const mcap::RecordingPlayback& playback,
                     const ReplayCounts& counts, Status& status) {
  status.Add("source", "mcap");
  status.Add("source_detail", "mcap " + options.path + " topic " + options.topic);
  status.Add("mcap_file", options.path);
  status.Add("mcap_topic", options.topic);
  status.Add("mcap_rate", options.rate);
  status.Add("mcap_mode", options.step ? "step" : options.loop ? "loop" : "once");
  status.Add("mcap_progress_percent", std::round(1000.0 * playback.progress()) / 10.0);
  status.Add("mcap_pass", counts.pass);
  status.Add("mcap_messages_played", playback.played());
  status.Add("mcap_published", counts.published);
  status.Add("mcap_dropped", counts.dropped);
  status.Add("mcap_malformed", counts.malformed);
  status.Add("mcap_truncated", playback.truncated() ? "yes" : "no");
  if (playback.truncated()) status.Raise(Level::kWarn, "recording truncated");
  if (counts.malformed > 0) status.Raise(Level::kWarn, "recorded samples do not deserialize");
  if (counts.dropped > 0) status.Raise(Level::kWarn, "samples dropped");
}

}  // namespace xhmap::service
