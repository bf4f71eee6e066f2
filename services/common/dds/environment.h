#ifndef XHMAP_DDS_ENVIRONMENT_H_
#define XHMAP_DDS_ENVIRONMENT_H_

#include <string>

namespace xhmap::dds {

// What the ROS 2 environment variables ask for, as ROS 2 users expect:
// ROS_DOMAIN_ID selects the domain (0 when unset), ROS_LOCALHOST_ONLY=1
// forces the localhost transport profile whatever the configuration says.
struct RosEnvironment {
  int domain_id = 0;
  bool localhost_only = false;
};

// Throws std::invalid_argument naming the variable when ROS_DOMAIN_ID is not
// an integer in [0, 232].
RosEnvironment ReadRosEnvironment();

// The transport profile to use: "localhost" when localhost_only, else
// 'configured'.
std::string EffectiveTransportProfile(const RosEnvironment& env, const std::string& configured);

// Prefixes a ROS 2 topic name for DDS: "rt/" + namespace + "/" + name.
// TopicName("", "obstacles/grid") == "rt/obstacles/grid",
// TopicName("robot1", "obstacles/grid") == "rt/robot1/obstacles/grid".
std::string TopicName(const std::string& ros_namespace, const std::string& name);

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_ENVIRONMENT_H_
