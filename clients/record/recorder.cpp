#include "clients/record/recorder.h"

#include <map>
#include <string>

#include "clients/record/message_definition.h"

namespace xhmap::record {

Recorder::Recorder(dds::Participant& participant, mcap::McapWriter& writer,
                   const std::vector<RecordedTopic>& topics)
    : writer_(writer),
      channel_ids_([&] {
        std::vector<std::uint16_t> ids;
        std::map<std::string, std::uint16_t> schemas;  // ROS type -> schema id
        for (const RecordedTopic& topic : topics) {
          const std::string& type = topic.kind.ros_type;
          if (schemas.count(type) == 0) {
            schemas[type] = writer.AddSchema(type, "ros2msg", FullMessageDefinition(type));
          }
          ids.push_back(writer.AddChannel(
              schemas[type], topic.ros_name, "cdr",
              {{"offered_qos_profiles", OfferedQosYaml(topic.kind.qos_profile)}}));
        }
        return ids;
      }()),
      readers_(participant, topics) {}

std::size_t Recorder::Poll(std::chrono::milliseconds timeout) {
  return readers_.Poll(timeout, [this](std::size_t topic, const dds::RawSample& sample,
                                       std::uint64_t received_ns, std::uint64_t sent_ns) {
    // Log time the reception time, publish time the writer's; sequence 0,
    // as rosbag2 writes it.
    writer_.Write(channel_ids_[topic], 0, received_ns, sent_ns, sample.bytes.data(),
                  sample.bytes.size());
  });
}

}  // namespace xhmap::record
