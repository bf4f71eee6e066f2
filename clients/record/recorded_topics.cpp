#include "clients/record/recorded_topics.h"

#include <set>

#include "services/common/dds/endpoints.h"
#include "services/common/dds/topic_limits.h"

namespace xhmap::record {
namespace {

// The largest image accepted on the image topics [bytes]: 4096 x 4096 32FC1.
const std::uint32_t kImageMaxSampleBytes = dds::SampleBytes(4096ull * 4096 * 4);

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

const std::vector<TopicKind>& KnownTopics() {
  static const std::vector<TopicKind> topics = {
      {"stereo/disparity", "stereo_msgs/msg/DisparityImage", "sensor_data", kImageMaxSampleBytes,
       4},
      {"stereo/left/image_rect", "sensor_msgs/msg/Image", "sensor_data", kImageMaxSampleBytes, 4},
      {"tilt/imu", "sensor_msgs/msg/Imu", "sensor_data", dds::kImuMaxSampleBytes, 50},
      // The map profile's writers keep the last grid for late joiners: a
      // transient local reader gets it even when the recorder starts last.
      {"obstacles/grid", "nav_msgs/msg/OccupancyGrid", "map", dds::kGridMaxSampleBytes, 4},
      {"obstacles/xhmap", "xhmap_msgs/msg/XHMap", "default", dds::kXhMapMaxSampleBytes, 10},
      {"obstacles/tracks", "xhmap_msgs/msg/ObstacleArray", "default", dds::kTracksMaxSampleBytes,
       10},
      {"diagnostics", "diagnostic_msgs/msg/DiagnosticArray", "default",
       dds::kDiagnosticsMaxSampleBytes, 10},
  };
  return topics;
}

std::vector<std::string> DefaultTopics() {
  return {"/stereo/disparity", "/tilt/imu", "/obstacles/grid", "/obstacles/tracks", "/diagnostics"};
}

std::string KnownTopicList() {
  std::string out;
  for (const TopicKind& kind : KnownTopics()) out += (out.empty() ? "/" : ", /") + kind.name;
  return out;
}

std::optional<RecordedTopic> ResolveTopic(const std::string& given) {
  std::string name = given;
  if (name.rfind("rt/", 0) == 0) name = name.substr(3);
  while (!name.empty() && name.front() == '/') name.erase(0, 1);
  if (name.empty() || name.back() == '/' || name.find("//") != std::string::npos) {
    return std::nullopt;
  }
  for (const TopicKind& kind : KnownTopics()) {
    if (name == kind.name || EndsWith(name, "/" + kind.name)) {
      return RecordedTopic{"/" + name, "rt/" + name, kind};
    }
  }
  return std::nullopt;
}

std::optional<std::vector<RecordedTopic>> ResolveTopics(const std::vector<std::string>& given,
                                                        std::string* unknown) {
  std::vector<RecordedTopic> topics;
  std::set<std::string> seen;
  for (const std::string& name : given) {
    const auto topic = ResolveTopic(name);
    if (!topic) {
      *unknown = name;
      return std::nullopt;
    }
    if (seen.insert(topic->dds_name).second) topics.push_back(*topic);
  }
  return topics;
}

std::string DdsTypeName(const std::string& ros_type) {
  const auto slash = ros_type.rfind('/');
  std::string prefix = ros_type.substr(0, slash + 1);
  for (std::size_t at = prefix.find('/'); at != std::string::npos; at = prefix.find('/', at + 2)) {
    prefix.replace(at, 1, "::");
  }
  return prefix + "dds_::" + ros_type.substr(slash + 1) + "_";
}

std::string OfferedQosYaml(const std::string& qos_profile) {
  // rmw's enums: history 1 keep last; reliability 1 reliable, 2 best
  // effort; durability 1 transient local, 2 volatile; liveliness 1
  // automatic. Durations unset are "infinite" as rmw writes them.
  int depth = 10, reliability = 1, durability = 2;
  if (qos_profile == "sensor_data") {
    depth = 5;
    reliability = 2;
  } else if (qos_profile == "map") {
    depth = 1;
    durability = 1;
  }
  const std::string infinite = "\n    sec: 2147483647\n    nsec: 4294967295";
  return "- history: 1\n  depth: " + std::to_string(depth) +
         "\n  reliability: " + std::to_string(reliability) +
         "\n  durability: " + std::to_string(durability) + "\n  deadline:" + infinite +
         "\n  lifespan:" + infinite + "\n  liveliness: 1\n  liveliness_lease_duration:" + infinite +
         "\n  avoid_ros_namespace_conventions: false";
}

}  // namespace xhmap::record
