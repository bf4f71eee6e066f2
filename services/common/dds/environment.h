#ifndef XHMAP_DDS_ENVIRONMENT_H_
#define XHMAP_DDS_ENVIRONMENT_H_

#include <string>
#include <vector>

#include "services/common/dds/security.h"

namespace xhmap::dds {

// ROS_AUTOMATIC_DISCOVERY_RANGE (ROS 2 Jazzy and later).
enum class DiscoveryRange { kOff, kLocalhost, kSubnet, kSystemDefault };

// "OFF", "LOCALHOST", "SUBNET", "SYSTEM_DEFAULT".
const char* DiscoveryRangeName(DiscoveryRange range);

// What the ROS 2 environment variables ask for, read by rcl's rules:
//   ROS_DOMAIN_ID                  unset or empty: 0. Otherwise a number as
//                                  strtoul reads it with base 0 (leading
//                                  blanks skipped, 0x hex, leading 0 octal);
//                                  characters after a number are ignored
//                                  (with a warning here), no number at all
//                                  is an error, and so is a value outside
//                                  0..232 (Fast DDS' ports end there).
//   ROS_LOCALHOST_ONLY             deprecated; a value starting with '1'
//                                  means LOCALHOST with no static peers,
//                                  whatever the two variables below say.
//   ROS_AUTOMATIC_DISCOVERY_RANGE  unset or empty: SUBNET; OFF, LOCALHOST,
//                                  SUBNET, SYSTEM_DEFAULT; anything else:
//                                  LOCALHOST with a warning, as rcl does.
//   ROS_STATIC_PEERS               ';'-separated addresses or host names,
//                                  empty items skipped, items of 256
//                                  characters or more skipped with a
//                                  warning; not read when the range is OFF.
struct RosEnvironment {
  int domain_id = 0;
  DiscoveryRange range = DiscoveryRange::kSubnet;
  std::vector<std::string> static_peers;
  // ROS_SECURITY_*, for ResolveSecurity.
  SecurityVariables security;
  // What rcl would warn about (one line each, naming the variable).
  std::vector<std::string> warnings;
};

// The ROS_SECURITY_* variables of this process (what they mean:
// ResolveSecurity in security.h). Part of ReadRosEnvironment.
SecurityVariables ReadSecurityVariables();

// Reads the variables. Throws std::invalid_argument naming ROS_DOMAIN_ID and
// the accepted values when it holds no number or one outside 0..232.
RosEnvironment ReadRosEnvironment();

// What the participant is made of once the environment has had its say.
struct Discovery {
  // Participant profile of the XML file; empty for SYSTEM_DEFAULT: the
  // factory's default participant QoS (Fast DDS' defaults, or the XML
  // profile marked is_default_profile).
  std::string transport_profile;
  bool off = false;  // discover no other participant
  // Locators the participant announces itself to, besides the profile's:
  // the static peers, and for SUBNET with peers also the multicast group
  // (which a non-empty list would otherwise replace).
  std::vector<std::string> initial_peers;
};

// The participant per range, as rmw_fastrtps makes it from its profile:
//   OFF             localhost, discovering no other participant and
//                   announcing itself to no one
//   LOCALHOST       localhost (127.0.0.1 and shared memory, 32 participants a
//                   host) plus the static peers, which it reaches on the
//                   loopback only, then 127.0.0.1 (as rmw_fastrtps adds it)
//   SUBNET          'configured' as it is (rmw_fastrtps leaves its profile's
//                   transports alone), plus the static peers and then the
//                   multicast group; unset means SUBNET, so with no variable
//                   set 'configured' applies unchanged
//   SYSTEM_DEFAULT  no profile: Fast DDS' defaults (static peers not used)
Discovery ResolveDiscovery(const RosEnvironment& env, const std::string& configured);

// The transport profile every program takes when neither its configuration
// nor its command line names one: Fast DDS' defaults (shared memory, UDPv4 on
// every interface, multicast discovery), what a stock ROS 2 node on
// rmw_fastrtps uses. With no ROS 2 variable set (SUBNET) it reaches the
// subnet, as such a node does; ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST keeps
// it on this machine.
inline constexpr const char* kDefaultTransport = "default";

// The peer LOCALHOST always announces to.
inline constexpr const char* kLoopbackPeer = "127.0.0.1";

// The multicast group Fast DDS announces participants to by default.
inline constexpr const char* kDefaultMulticastGroup = "239.255.0.1";

// Prefixes a ROS 2 topic name for DDS: "rt/" + namespace + "/" + name.
// TopicName("", "obstacles/grid") == "rt/obstacles/grid",
// TopicName("robot1", "obstacles/grid") == "rt/robot1/obstacles/grid".
std::string TopicName(const std::string& ros_namespace, const std::string& name);

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_ENVIRONMENT_H_
