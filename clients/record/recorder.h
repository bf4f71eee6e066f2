#ifndef XHMAP_RECORD_RECORDER_H_
#define XHMAP_RECORD_RECORDER_H_

#include <chrono>
#include <cstdint>
#include <vector>

#include "clients/record/recorded_topics.h"
#include "clients/record/topic_readers.h"
#include "services/common/dds/participant.h"
#include "services/common/mcap/mcap_writer.h"

namespace xhmap::record {

// The DDS side of xhmap-record: one raw reader per topic (TopicReaders), each sample
// written to the MCAP file as the bytes that arrived (CDR with its
// encapsulation header) on the topic's channel, as rosbag2 records: log
// time the reception time, publish time the writer's source timestamp.
// The schemas (ros2msg definitions) and channels (ROS names, "cdr") are
// added when the recorder is made. Samples are taken and written on the
// owner's thread (Poll), never on a DDS thread.
class Recorder {
 public:
  // Throws dds::DdsError, UnknownMessageType.
  Recorder(dds::Participant& participant, mcap::McapWriter& writer,
           const std::vector<RecordedTopic>& topics);
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Waits up to 'timeout' for data, then writes every sample waiting;
  // returns how many. Throws what McapWriter::Write throws.
  std::size_t Poll(std::chrono::milliseconds timeout);
  // Wakes a Poll that waits (to stop).
  void Interrupt() { readers_.Interrupt(); }

  // Samples dropped for being over their topic's size limit.
  std::uint64_t oversized() const { return readers_.oversized(); }

 private:
  mcap::McapWriter& writer_;
  std::vector<std::uint16_t> channel_ids_;  // by topic
  TopicReaders readers_;
};

}  // namespace xhmap::record

#endif  // XHMAP_RECORD_RECORDER_H_
