// The ROS 2 graph a participant announces (services/common/dds/ros_graph.h):
// which endpoints it lists, and what another participant receives on
// ros_discovery_info.
#include "services/common/dds/ros_graph.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "DiagnosticArrayPubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "tests/dds/test_participant.h"

namespace xhmap::dds {
namespace {

namespace rdc = rmw_dds_common::msg::dds_;
using diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType;

using testing::TestParticipantOptions;

std::vector<Gid> Gids(const std::vector<rdc::Gid_>& messages) {
  std::vector<Gid> gids;
  for (const auto& m : messages) gids.push_back(m.data());
  return gids;
}

const rdc::NodeEntitiesInfo_& OnlyNode(const rdc::ParticipantEntitiesInfo_& info) {
  EXPECT_EQ(info.node_entities_info_seq().size(), 1u);
  return info.node_entities_info_seq().front();
}

TEST(RosGraphTest, ListsTheEndpointsMadeWhileItLives) {
  Participant participant(TestParticipantOptions("graph_lists"));
  RosGraph graph(participant, "/xhmap", "obstacles");
  const Gid participant_gid = GidOf(participant.get()->guid());
  EXPECT_EQ(graph.Info().gid().data(), participant_gid);
  EXPECT_EQ(OnlyNode(graph.Info()).node_namespace().to_string(), "/xhmap");
  EXPECT_EQ(OnlyNode(graph.Info()).node_name().to_string(), "obstacles");
  EXPECT_TRUE(OnlyNode(graph.Info()).writer_gid_seq().empty());  // not its own writer

  Writer<DiagnosticArray_PubSubType> writer(participant, "rt/test/graph_a", "default");
  auto reader = std::make_unique<Reader<DiagnosticArray_PubSubType>>(participant, "rt/test/graph_b",
                                                                     "default");
  EXPECT_EQ(Gids(OnlyNode(graph.Info()).writer_gid_seq()),
            std::vector<Gid>{GidOf(writer.get()->guid())});
  const Gid reader_gid = GidOf(reader->get()->guid());
  EXPECT_EQ(Gids(OnlyNode(graph.Info()).reader_gid_seq()), std::vector<Gid>{reader_gid});
  // Every endpoint belongs to the participant: its gid shares the prefix.
  EXPECT_TRUE(
      std::equal(participant_gid.begin(), participant_gid.begin() + 12, reader_gid.begin()));

  reader.reset();
  EXPECT_TRUE(OnlyNode(graph.Info()).reader_gid_seq().empty());
  EXPECT_EQ(OnlyNode(graph.Info()).writer_gid_seq().size(), 1u);
}

TEST(RosGraphTest, EndpointsOutlivingTheGraphAreNotReported) {
  Participant participant(TestParticipantOptions("graph_outlived"));
  Writer<DiagnosticArray_PubSubType> before(participant, "rt/test/graph_c", "default");
  {
    RosGraph graph(participant, "/xhmap", "camera");
    EXPECT_TRUE(OnlyNode(graph.Info()).writer_gid_seq().empty());  // made before the graph
  }
  EXPECT_EQ(participant.endpoint_observer(), nullptr);
  Writer<DiagnosticArray_PubSubType> after(participant, "rt/test/graph_d", "default");
}

TEST(RosGraphTest, RefusesABadNodeName) {
  Participant participant(TestParticipantOptions("graph_bad_name"));
  EXPECT_THROW(RosGraph(participant, "/xhmap", "2d"), DdsError);
  EXPECT_EQ(participant.endpoint_observer(), nullptr);
}

TEST(RosGraphTest, AnotherParticipantReceivesTheLatestAnnouncement) {
  Participant announcing(TestParticipantOptions("graph_announcing"));
  RosGraph graph(announcing, "/xhmap", "tilt");
  Writer<DiagnosticArray_PubSubType> writer(announcing, "rt/test/graph_e", "default");
  const Gid writer_gid = GidOf(writer.get()->guid());

  // Joins after the announcement: transient local delivers the last one.
  Participant listening(TestParticipantOptions("graph_listening"));
  Reader<rdc::ParticipantEntitiesInfo_PubSubType> reader(listening, kRosDiscoveryTopic, "map");
  rdc::ParticipantEntitiesInfo_ info;
  bool got = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!got && std::chrono::steady_clock::now() < deadline) {
    reader.Wait(std::chrono::milliseconds(100));
    while (!got && reader.Take(info)) {
      got = info.gid().data() == GidOf(announcing.get()->guid());  // not another test's
    }
  }
  ASSERT_TRUE(got) << "no ParticipantEntitiesInfo of the announcing participant in 10 s";
  EXPECT_EQ(OnlyNode(info).node_name().to_string(), "tilt");
  EXPECT_EQ(Gids(OnlyNode(info).writer_gid_seq()), std::vector<Gid>{writer_gid});
  EXPECT_TRUE(OnlyNode(info).reader_gid_seq().empty());
}

}  // namespace
}  // namespace xhmap::dds
