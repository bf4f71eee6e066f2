#include "clients/record/topic_readers.h"

#include <algorithm>
#include <cstdio>

namespace xhmap::record {
namespace {

// [ns] since the epoch; 0 for a time Fast DDS did not fill in.
std::uint64_t Nanoseconds(const eprosima::fastrtps::rtps::Time_t& t) {
  const std::int64_t ns = t.to_ns();
  return ns > 0 ? static_cast<std::uint64_t>(ns) : 0;
}

std::uint64_t Now() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace

TopicReaders::TopicReaders(dds::Participant& participant, const std::vector<RecordedTopic>& topics)
    : topics_(topics) {
  for (const RecordedTopic& topic : topics_) {
    dds::ReaderLimits limits = dds::SampleLimit(topic.kind.max_sample_bytes);
    limits.max_samples = topic.kind.history_depth;
    readers_.push_back(std::make_unique<dds::RawReader>(
        participant, topic.dds_name, DdsTypeName(topic.kind.ros_type), topic.kind.qos_profile,
        limits, [this] { Notify(); }));
  }
}

TopicReaders::~TopicReaders() {
  // The readers go first: their callbacks use this object.
  readers_.clear();
}

void TopicReaders::Notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++arrivals_;
  }
  cv_.notify_all();
}

void TopicReaders::Interrupt() { Notify(); }

std::size_t TopicReaders::Poll(std::chrono::milliseconds timeout, const Sink& sink) {
  {
    // No reader is asked anything while mutex_ is held: the DDS thread
    // calls Notify holding the reader's lock (see dds::Reader::Wait).
    std::unique_lock<std::mutex> lock(mutex_);
    if (!left_over_) cv_.wait_for(lock, timeout, [&] { return arrivals_ != handled_; });
    handled_ = arrivals_;
  }
  left_over_ = false;
  std::size_t taken = 0;
  eprosima::fastdds::dds::SampleInfo info;
  for (std::size_t i = 0; i < readers_.size(); ++i) {
    // At most a history's worth from each topic: a topic that arrives as
    // fast as the sink takes it (a slow disk, a slow client, a sanitized
    // build) would otherwise keep this loop, and the caller's progress and
    // stop checks, waiting for ever. What is left is taken by the next
    // Poll, which then does not wait.
    const std::size_t most = std::max(1, topics_[i].kind.history_depth);
    std::size_t from_topic = 0;
    while (from_topic < most && readers_[i]->Take(sample_, info)) {
      const std::uint64_t received = Nanoseconds(info.reception_timestamp);
      const std::uint64_t log_time = received > 0 ? received : Now();
      const std::uint64_t sent = Nanoseconds(info.source_timestamp);
      sink(i, sample_, log_time, sent > 0 ? sent : log_time);
      ++taken;
      ++from_topic;
    }
    left_over_ = left_over_ || from_topic == most;
  }
  return taken;
}

std::uint64_t TopicReaders::oversized() const {
  std::uint64_t n = 0;
  for (const auto& reader : readers_) n += reader->oversized();
  return n;
}

void ReportOversized(const char* program, std::uint64_t oversized) {
  if (oversized == 0) return;
  std::fprintf(stderr, "%s: %llu samples over their topic's size limit were dropped\n", program,
               static_cast<unsigned long long>(oversized));
}

}  // namespace xhmap::record
