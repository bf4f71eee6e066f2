// The ROS 2 graph ids and node names of services/common/dds/ros_graph.h.
#include "services/common/dds/ros_graph.h"

#include <string>

#include <gtest/gtest.h>

#include "services/common/testing/error_of.h"

namespace xhmap::dds {
namespace {

using testing::ErrorOf;

eprosima::fastrtps::rtps::GUID_t NumberedGuid() {
  eprosima::fastrtps::rtps::GUID_t guid;
  for (int i = 0; i < 12; ++i) guid.guidPrefix.value[i] = static_cast<std::uint8_t>(0x10 + i);
  for (int i = 0; i < 4; ++i) guid.entityId.value[i] = static_cast<std::uint8_t>(0xa0 + i);
  return guid;
}

TEST(GidTest, IsThePrefixThenTheEntityIdInWireOrder) {
  const Gid gid = GidOf(NumberedGuid());
  const Gid expected = {0x10, 0x11, 0x12, 0x13, 0x14, 0x15, 0x16, 0x17,
                        0x18, 0x19, 0x1a, 0x1b, 0xa0, 0xa1, 0xa2, 0xa3};
  EXPECT_EQ(gid, expected);
}

TEST(GidTest, AParticipantsBuiltinEntityIdEndsItsGid) {
  // ENTITYID_RTPSParticipant, 00 00 01 c1: what ROS 2 tools key participants by.
  eprosima::fastrtps::rtps::GUID_t guid = NumberedGuid();
  guid.entityId = eprosima::fastrtps::rtps::c_EntityId_RTPSParticipant;
  const Gid gid = GidOf(guid);
  EXPECT_EQ(gid[11], 0x1b);
  EXPECT_EQ(gid[12], 0x00);
  EXPECT_EQ(gid[13], 0x00);
  EXPECT_EQ(gid[14], 0x01);
  EXPECT_EQ(gid[15], 0xc1);
}

TEST(GidTest, MessageCarriesTheSameBytes) {
  const Gid gid = GidOf(NumberedGuid());
  EXPECT_EQ(ToMessage(gid).data(), gid);
  EXPECT_EQ(ToMessage(gid).data().size(), 16u);
}

TEST(NodeNameTest, NamespaceIsXhmapUnderTheRosNamespace) {
  EXPECT_EQ(NodeNamespace(""), "/xhmap");
  EXPECT_EQ(NodeNamespace("robot1"), "/robot1/xhmap");
  EXPECT_EQ(NodeNamespace("fleet/robot1"), "/fleet/robot1/xhmap");
  EXPECT_EQ(NodeNamespace("/robot1/"), "/robot1/xhmap");
  EXPECT_EQ(NodeNamespace("//"), "/xhmap");
}

TEST(NodeNameTest, AcceptsRosNames) {
  EXPECT_EQ(ErrorOf<DdsError>([] { CheckNodeName("/", "camera"); }), "");
  EXPECT_EQ(ErrorOf<DdsError>([] { CheckNodeName("/xhmap", "obstacles"); }), "");
  EXPECT_EQ(ErrorOf<DdsError>([] { CheckNodeName("/robot_1/xhmap", "_tilt2"); }), "");
}

TEST(NodeNameTest, RefusesWhatRosRefuses) {
  for (const char* ns : {"", "xhmap", "/xhmap/", "//xhmap", "/1robot", "/ro-bot", "/a b"}) {
    EXPECT_NE(ErrorOf<DdsError>([&] { CheckNodeName(ns, "camera"); }).find("node namespace"),
              std::string::npos)
        << ns;
  }
  for (const char* name : {"", "2d", "cam/era", "cam-era", "cam era"}) {
    EXPECT_NE(ErrorOf<DdsError>([&] { CheckNodeName("/xhmap", name); }).find("node name '"),
              std::string::npos)
        << name;
  }
}

TEST(NodeNameTest, LengthLimitIsTheMessageBound) {
  const std::string name(kMaxNodeNameChars, 'n');
  EXPECT_EQ(ErrorOf<DdsError>([&] { CheckNodeName("/xhmap", name); }), "");
  EXPECT_NE(ErrorOf<DdsError>([&] { CheckNodeName("/xhmap", name + "n"); }), "");
  const std::string ns = "/" + std::string(kMaxNodeNameChars - 1, 'n');
  EXPECT_EQ(ErrorOf<DdsError>([&] { CheckNodeName(ns, "camera"); }), "");
  EXPECT_NE(ErrorOf<DdsError>([&] { CheckNodeName(ns + "n", "camera"); }), "");
}

}  // namespace
}  // namespace xhmap::dds
