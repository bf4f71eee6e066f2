#ifndef XHMAP_RECORD_RECORDED_TOPICS_H_
#define XHMAP_RECORD_RECORDED_TOPICS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace xhmap::record {

// A topic the recorder knows: what the project's services publish on it.
struct TopicKind {
  std::string name;         // ROS name without namespace or slash: "obstacles/grid"
  std::string ros_type;     // "nav_msgs/msg/OccupancyGrid"
  std::string qos_profile;  // the writers' data_writer profile, read with the same name
  std::uint32_t max_sample_bytes;
  int history_depth;  // samples the reader holds before the recorder takes them
};

// Every topic that can be recorded, and the ones recorded by default.
const std::vector<TopicKind>& KnownTopics();
std::vector<std::string> DefaultTopics();
// The ROS names of KnownTopics() for messages: "/stereo/disparity, /tilt/imu, ...".
std::string KnownTopicList();

// One topic to record.
struct RecordedTopic {
  std::string ros_name;  // "/obstacles/grid", "/robot1/obstacles/grid"
  std::string dds_name;  // "rt/obstacles/grid"
  TopicKind kind;
};

// The topic a user named: a ROS name ("/obstacles/grid", "obstacles/grid",
// with a namespace "/robot1/obstacles/grid") or a DDS name
// ("rt/obstacles/grid"); nothing when it is not a known topic.
std::optional<RecordedTopic> ResolveTopic(const std::string& given);

// The topics 'given' names (ResolveTopic), in order, each once however often
// it is named (by DDS name). Nothing when one is not a known topic; that
// name is then in 'unknown'.
std::optional<std::vector<RecordedTopic>> ResolveTopics(const std::vector<std::string>& given,
                                                        std::string* unknown);

// "nav_msgs/msg/OccupancyGrid" -> "nav_msgs::msg::dds_::OccupancyGrid_", the
// type name ROS 2 writers announce.
std::string DdsTypeName(const std::string& ros_type);

// The channel metadata "offered_qos_profiles" rosbag2 stores: the QoS of
// the profile's writers, as the YAML list `ros2 bag play` reads to publish
// with the same QoS (integer policies, which every rosbag2 version reads).
std::string OfferedQosYaml(const std::string& qos_profile);

}  // namespace xhmap::record

#endif  // XHMAP_RECORD_RECORDED_TOPICS_H_
