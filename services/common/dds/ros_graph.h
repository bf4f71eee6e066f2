#ifndef XHMAP_DDS_ROS_GRAPH_H_
#define XHMAP_DDS_ROS_GRAPH_H_

#include <array>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/rtps/common/Guid.h>

#include "ParticipantEntitiesInfoPubSubTypes.h"
#include "services/common/dds/endpoint_observer.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/participant.h"

namespace xhmap::dds {

// The DDS topic of the ROS 2 graph; rmw uses it as is, without "rt/".
inline constexpr char kRosDiscoveryTopic[] = "ros_discovery_info";
// Its QoS: reliable, transient local, keep last 1 (as rmw_fastrtps makes it).
inline constexpr char kRosDiscoveryProfile[] = "ros_discovery_info";
// Longest node name or namespace rmw_dds_common/msg/NodeEntitiesInfo holds.
inline constexpr std::size_t kMaxNodeNameChars = 256;

// The ROS 2 id of a DDS entity in the Jazzy layout of rmw_dds_common/msg/Gid
// (16 bytes; Humble had 24): the 12 bytes of the GUID prefix, then the 4 of
// the entity id, in the order they go on the wire, as rmw_fastrtps fills it.
using Gid = std::array<std::uint8_t, 16>;
Gid GidOf(const eprosima::fastrtps::rtps::GUID_t& guid);
rmw_dds_common::msg::dds_::Gid_ ToMessage(const Gid& gid);

// The namespace of the xhmap nodes: "/xhmap", under the configured ROS
// namespace when there is one ("robot1" and "/robot1/" -> "/robot1/xhmap").
std::string NodeNamespace(const std::string& ros_namespace);

// Throws DdsError saying why unless 'node_namespace' is absolute ("/" or
// "/a/b", tokens of letters, digits and '_', not starting with a digit) and
// 'node_name' is one such token, each at most kMaxNodeNameChars long.
void CheckNodeName(const std::string& node_namespace, const std::string& node_name);

// Announces one ROS 2 node for a participant the way rmw does, so that
// `ros2 node list` and `ros2 topic info -v` name it: owns the participant's
// ros_discovery_info writer and publishes ParticipantEntitiesInfo (the
// participant's gid and this node with the gids of its readers and writers)
// at once and whenever a Writer or Reader is made or deleted on the
// participant while the graph lives. Make it right after the Participant,
// before the node's endpoints, so that it sees them all and outlives them.
class RosGraph final : public EndpointObserver {
 public:
  RosGraph(Participant& participant, const std::string& node_namespace,
           const std::string& node_name);
  ~RosGraph() override;
  RosGraph(const RosGraph&) = delete;
  RosGraph& operator=(const RosGraph&) = delete;

  void EndpointAdded(const eprosima::fastrtps::rtps::GUID_t& guid, EndpointKind kind) override;
  void EndpointRemoved(const eprosima::fastrtps::rtps::GUID_t& guid) override;

  // The message as last published.
  rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ Info() const;

 private:
  void Publish();  // with mutex_ held

  Participant& participant_;
  Writer<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType> writer_;
  mutable std::mutex mutex_;
  std::vector<Gid> readers_;  // in the order they were made
  std::vector<Gid> writers_;
  rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ info_;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_ROS_GRAPH_H_
