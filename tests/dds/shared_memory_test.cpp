// Data sharing of services/common/dds: a CheckedType with a shared bound,
// which participants declare it, and a writer and reader that use it.
#include <chrono>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "DisparityImagePubSubTypes.h"
#include "services/common/dds/checked_type.h"
#include "services/common/dds/endpoints.h"
#include "tests/dds/test_participant.h"

namespace xhmap::dds {
namespace {

using stereo_msgs::msg::dds_::DisparityImage_;
using stereo_msgs::msg::dds_::DisparityImage_PubSubType;

DisparityImage_ Disparity(std::size_t data_bytes, std::int32_t stamp_s = 0) {
  DisparityImage_ m;
  m.header().stamp().sec(stamp_s);
  m.image().encoding("32FC1");
  m.image().data().assign(data_bytes, 7);
  m.f(500.0f);
  return m;
}

// serialize() into a payload of the type's size, as Fast DDS gives a
// bounded type; the serialized length, or 0 when refused.
std::uint32_t SerializedLength(CheckedType<DisparityImage_PubSubType>& type, DisparityImage_ m) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  return type.serialize(&m, &payload) ? payload.length : 0;
}

TEST(SharedBoundTest, WithoutABoundTheTypeStaysUnbounded) {
  const CheckedType<DisparityImage_PubSubType> type;
  EXPECT_FALSE(type.is_bounded());
  EXPECT_EQ(type.shared_bound(), 0u);
  EXPECT_EQ(type.m_typeSize, DisparityImage_PubSubType().m_typeSize);
}

TEST(SharedBoundTest, ABoundIsTheTypeSize) {
  const CheckedType<DisparityImage_PubSubType> type(1u << 20);
  EXPECT_TRUE(type.is_bounded());
  EXPECT_EQ(type.m_typeSize, 1u << 20);
}

TEST(SharedBoundTest, ASampleOfExactlyTheBoundIsWrittenOneMoreIsRefused) {
  CheckedType<DisparityImage_PubSubType> probe(1u << 20);
  const std::uint32_t empty = SerializedLength(probe, Disparity(0));
  ASSERT_GT(empty, 0u);
  // The fields after the data are 4-byte aligned: 4 more data bytes are 4
  // more serialized bytes, and 1 more is 4 more too.
  CheckedType<DisparityImage_PubSubType> type(empty + 4000);
  EXPECT_EQ(SerializedLength(type, Disparity(4000)), empty + 4000);
  EXPECT_EQ(SerializedLength(type, Disparity(4001)), 0u);
}

TEST(SharedMemoryTest, ParticipantsWithShmAndNoSecurityShare) {
  ParticipantOptions localhost = testing::TestParticipantOptions("shm_localhost");
  ParticipantOptions udp = localhost;
  udp.transport_profile = "udp";
  udp.name = "shm_udp";
  // The udp profile listens on every interface: announcing nothing keeps
  // this participant's traffic off the network.
  udp.discovery_off = true;
  Participant with_shm(localhost);
  Participant without_shm(udp);
  EXPECT_TRUE(with_shm.shares_memory());
  EXPECT_FALSE(without_shm.shares_memory());
  with_shm.GetTopic<DisparityImage_PubSubType>("rt/test/shared", 1u << 20);
  without_shm.GetTopic<DisparityImage_PubSubType>("rt/test/shared", 1u << 20);
  EXPECT_EQ(with_shm.CheckedTypeOf<DisparityImage_PubSubType>().shared_bound(), 1u << 20);
  EXPECT_EQ(without_shm.CheckedTypeOf<DisparityImage_PubSubType>().shared_bound(), 0u);
}

TEST(SharedMemoryTest, AWriterWithABoundDeliversAndRefusesLargerSamples) {
  Participant reading(testing::TestParticipantOptions("shm_reader"));
  Participant writing(testing::TestParticipantOptions("shm_writer"));
  ReaderLimits limits = SampleLimit(SampleBytes(64u << 10));
  limits.share_memory = true;
  Reader<DisparityImage_PubSubType> reader(reading, "rt/test/shared_disparity", "default", limits);
  Writer<DisparityImage_PubSubType> writer(writing, "rt/test/shared_disparity", "default",
                                           SampleBytes(64u << 10, 4096));
  EXPECT_TRUE(reading.CheckedTypeOf<DisparityImage_PubSubType>().is_bounded());
  ASSERT_TRUE(writer.WaitForReaders(1, std::chrono::seconds(10)));
  EXPECT_FALSE(writer.Write(Disparity((64u << 10) + 4096, 1)));  // above the writer's bound
  ASSERT_TRUE(writer.Write(Disparity(64u << 10, 2)));
  DisparityImage_ m;
  ASSERT_TRUE(testing::TakeWithin(reader, m, std::chrono::seconds(10)));
  EXPECT_EQ(m.header().stamp().sec(), 2);
  EXPECT_EQ(m.image().data().size(), 64u << 10);
  EXPECT_FALSE(reader.Take(m));
}

}  // namespace
}  // namespace xhmap::dds
