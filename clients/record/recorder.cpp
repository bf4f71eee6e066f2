#include "clients/record/recorder.h"

#include <map>
#include <string>

#include "clients/record/message_definition.h"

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

Recorder::Recorder(dds::Participant& participant, mcap::McapWriter& writer,
                   const std::vector<RecordedTopic>& topics)
    : writer_(writer) {
  std::map<std::string, std::uint16_t> schemas;  // ROS type -> schema id
  for (const RecordedTopic& topic : topics) {
    const std::string& type = topic.kind.ros_type;
    if (schemas.count(type) == 0) {
      schemas[type] = writer_.AddSchema(type, "ros2msg", FullMessageDefinition(type));
    }
    Stream stream;
    stream.topic = topic;
    stream.channel_id =
        writer_.AddChannel(schemas[type], topic.ros_name, "cdr",
                           {{"offered_qos_profiles", OfferedQosYaml(topic.kind.qos_profile)}});
    streams_.push_back(std::move(stream));
  }
  for (Stream& stream : streams_) {
    dds::ReaderLimits limits = dds::SampleLimit(stream.topic.kind.max_sample_bytes);
    limits.max_samples = stream.topic.kind.history_depth;
    stream.reader = std::make_unique<dds::RawReader>(
        participant, stream.topic.dds_name, DdsTypeName(stream.topic.kind.ros_type),
        stream.topic.kind.qos_profile, limits, [this] { Notify(); });
  }
}

Recorder::~Recorder() {
  // The readers go first: their callbacks use this object.
  for (Stream& stream : streams_) stream.reader.reset();
}

void Recorder::Notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++arrivals_;
  }
  cv_.notify_all();
}

void Recorder::Interrupt() { Notify(); }

std::size_t Recorder::Poll(std::chrono::milliseconds timeout) {
  {
    // No reader is asked anything while mutex_ is held: the DDS thread
    // calls Notify holding the reader's lock (see dds::Reader::Wait).
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return arrivals_ != handled_; });
    handled_ = arrivals_;
  }
  std::size_t written = 0;
  eprosima::fastdds::dds::SampleInfo info;
  for (Stream& stream : streams_) {
    while (stream.reader->Take(sample_, info)) {
      const std::uint64_t received = Nanoseconds(info.reception_timestamp);
      const std::uint64_t log_time = received > 0 ? received : Now();
      const std::uint64_t sent = Nanoseconds(info.source_timestamp);
      // Sequence 0, as rosbag2 writes it.
      writer_.Write(stream.channel_id, 0, log_time, sent > 0 ? sent : log_time,
                    sample_.bytes.data(), sample_.bytes.size());
      ++written;
    }
  }
  return written;
}

std::uint64_t Recorder::oversized() const {
  std::uint64_t n = 0;
  for (const Stream& stream : streams_) n += stream.reader->oversized();
  return n;
}

}  // namespace xhmap::record
