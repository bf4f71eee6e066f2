// What a reader does with bytes that are not a valid sample: the checks of
// services/common/dds/checked_type.h, alone and behind a live DDS reader.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "DiagnosticArrayPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "services/common/dds/checked_type.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/raw_bytes_type.h"
#include "services/common/testing/allocation_counter.h"
#include "tests/dds/hostile_samples.h"
#include "tests/dds/test_participant.h"

namespace xhmap::dds {
namespace {

using stereo_msgs::msg::dds_::DisparityImage_;
using stereo_msgs::msg::dds_::DisparityImage_PubSubType;
using testing::HostileCase;
using testing::HostileDisparityBytes;

constexpr std::uint32_t kNoLimit = 0xffffffffu;

Received Deserialize(const std::vector<std::uint8_t>& bytes, DisparityImage_& out,
                     std::uint32_t max_bytes = kNoLimit) {
  return DeserializeBytes<DisparityImage_PubSubType>(bytes.data(), bytes.size(), out, max_bytes);
}

TEST(CheckedTypeTest, TakesAValidSample) {
  DisparityImage_ m;
  ASSERT_EQ(Deserialize(HostileDisparityBytes(HostileCase::kGood, 8, 4, 12.5), m), Received::kOk);
  EXPECT_EQ(m.image().width(), 8u);
  EXPECT_EQ(m.image().height(), 4u);
  EXPECT_EQ(m.image().data().size(), 8u * 4 * 4);
  EXPECT_FLOAT_EQ(m.f(), 486.0f);
  EXPECT_EQ(m.header().stamp().sec(), 12);
}

TEST(CheckedTypeTest, BadBoolBytesAreMalformed) {
  for (const HostileCase c :
       {HostileCase::kBadBool2, HostileCase::kBadBool3, HostileCase::kBadBool255}) {
    DisparityImage_ m;
    EXPECT_EQ(Deserialize(HostileDisparityBytes(c, 8, 4, 1.0), m), Received::kMalformed);
  }
  // The same bytes with do_rectify 1 are fine: the test changes only that.
  auto bytes = HostileDisparityBytes(HostileCase::kBadBool2, 8, 4, 1.0);
  bytes[bytes.size() - 16] = 1;
  DisparityImage_ m;
  EXPECT_EQ(Deserialize(bytes, m), Received::kOk);
  EXPECT_TRUE(m.valid_window().do_rectify());
}

TEST(CheckedTypeTest, EveryTruncationIsMalformed) {
  const auto good = HostileDisparityBytes(HostileCase::kGood, 4, 2, 1.0);
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::vector<std::uint8_t> cut(good.begin(), good.begin() + n);
    DisparityImage_ m;
    EXPECT_EQ(Deserialize(cut, m), Received::kMalformed) << n << " of " << good.size() << " bytes";
  }
}

TEST(CheckedTypeTest, SequenceLongerThanThePayloadIsMalformed) {
  DisparityImage_ m;
  EXPECT_EQ(Deserialize(HostileDisparityBytes(HostileCase::kSequenceOverrun, 8, 4, 1.0), m),
            Received::kMalformed);
}

TEST(CheckedTypeTest, UnknownEncapsulationIsMalformed) {
  DisparityImage_ m;
  EXPECT_EQ(Deserialize(HostileDisparityBytes(HostileCase::kBadEncapsulation, 8, 4, 1.0), m),
            Received::kMalformed);
}

TEST(CheckedTypeTest, SizeLimitIsInclusive) {
  const auto bytes = HostileDisparityBytes(HostileCase::kGood, 8, 4, 1.0);
  const auto n = static_cast<std::uint32_t>(bytes.size());
  DisparityImage_ m;
  EXPECT_EQ(Deserialize(bytes, m, n), Received::kOk);
  EXPECT_EQ(Deserialize(bytes, m, n - 1), Received::kOversized);
}

TEST(CheckedTypeTest, AFailureLeavesNoBuffersBehind) {
  DisparityImage_ m;
  ASSERT_EQ(Deserialize(HostileDisparityBytes(HostileCase::kGood, 256, 256, 1.0), m),
            Received::kOk);
  ASSERT_GT(m.image().data().capacity(), 0u);
  EXPECT_EQ(Deserialize(HostileDisparityBytes(HostileCase::kTruncated, 256, 256, 1.0), m),
            Received::kMalformed);
  EXPECT_EQ(m.image().data().capacity(), 0u);
}

// A sequence count patched into the last four bytes of an otherwise empty
// message, followed by 'filler' zero bytes.
template <typename PubSubType>
std::vector<std::uint8_t> ClaimingElements(std::uint32_t count, std::size_t filler) {
  auto bytes = SerializeToBytes<PubSubType>(typename PubSubType::type());
  std::memcpy(&bytes[bytes.size() - 4], &count, 4);
  bytes.resize(bytes.size() + filler, 0);
  return bytes;
}

TEST(CheckedTypeTest, ObstacleCountBeyondThePayloadAllocatesNothingLarge) {
  // 4 M obstacles claimed with 4 MB behind the count: one byte an element
  // passes Fast CDR's own check, and resizing would take about 1 GB.
  const auto bytes =
      ClaimingElements<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType>(4u << 20, 4u << 20);
  xhmap_msgs::msg::dds_::ObstacleArray_ m;
  xhmap::testing::CountAllocations allocations;
  EXPECT_EQ(DeserializeBytes<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType>(
                bytes.data(), bytes.size(), m, kNoLimit),
            Received::kMalformed);
  EXPECT_LT(allocations.largest_bytes(), 2 * bytes.size());
}

TEST(CheckedTypeTest, ObstacleCountThatFitsIsTaken) {
  xhmap_msgs::msg::dds_::ObstacleArray_ m;
  m.obstacles().resize(3);
  m.obstacles()[2].id(7);
  const auto bytes = SerializeToBytes<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType>(m);
  xhmap_msgs::msg::dds_::ObstacleArray_ out;
  ASSERT_EQ(DeserializeBytes<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType>(
                bytes.data(), bytes.size(), out, kNoLimit),
            Received::kOk);
  ASSERT_EQ(out.obstacles().size(), 3u);
  EXPECT_EQ(out.obstacles()[2].id(), 7u);
}

TEST(CheckedTypeTest, DiagnosticValueCountBeyondThePayloadAllocatesNothingLarge) {
  namespace dm = diagnostic_msgs::msg::dds_;
  // One status whose key/value count claims 1 M entries over 1 MB.
  dm::DiagnosticArray_ a;
  a.status().resize(1);
  auto bytes = SerializeToBytes<dm::DiagnosticArray_PubSubType>(a);
  const std::uint32_t claim = 1u << 20;
  std::memcpy(&bytes[bytes.size() - 4], &claim, 4);
  bytes.resize(bytes.size() + (1u << 20), 0);
  dm::DiagnosticArray_ m;
  xhmap::testing::CountAllocations allocations;
  EXPECT_EQ(
      DeserializeBytes<dm::DiagnosticArray_PubSubType>(bytes.data(), bytes.size(), m, kNoLimit),
      Received::kMalformed);
  EXPECT_LT(allocations.largest_bytes(), 2 * bytes.size());

  // A real array with values goes through.
  a.status()[0].name("n");
  a.status()[0].values().resize(2);
  a.status()[0].values()[1].key("k");
  a.status()[0].values()[1].value("v");
  const auto good = SerializeToBytes<dm::DiagnosticArray_PubSubType>(a);
  ASSERT_EQ(DeserializeBytes<dm::DiagnosticArray_PubSubType>(good.data(), good.size(), m, kNoLimit),
            Received::kOk);
  ASSERT_EQ(m.status().size(), 1u);
  ASSERT_EQ(m.status()[0].values().size(), 2u);
  EXPECT_EQ(m.status()[0].values()[1].value(), "v");
}

// A live reader behind a participant, fed by a raw writer of another.
class CheckedReaderTest : public ::testing::Test {
 protected:
  static ParticipantOptions Options(const std::string& name) {
    return testing::TestParticipantOptions(name);
  }
};

TEST_F(CheckedReaderTest, MalformedSamplesAreCountedAndTheNextOneIsTaken) {
  Participant reading(Options("checked_reader"));
  Participant writing(Options("raw_writer"));
  ReaderLimits limits;
  limits.max_sample_bytes = 1u << 20;
  Reader<DisparityImage_PubSubType> reader(reading, "rt/test/disparity", "default", limits);
  RawWriter writer(writing, "rt/test/disparity", "stereo_msgs::msg::dds_::DisparityImage_",
                   "default");
  ASSERT_TRUE(writer.WaitForReaders(1, std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));

  for (const HostileCase c : {HostileCase::kBadBool2, HostileCase::kTruncated,
                              HostileCase::kSequenceOverrun, HostileCase::kBadEncapsulation}) {
    ASSERT_TRUE(writer.Write(HostileDisparityBytes(c, 16, 8, 1.0)));
  }
  ASSERT_TRUE(writer.Write(HostileDisparityBytes(HostileCase::kGood, 640, 480, 2.0)));  // too big
  ASSERT_TRUE(writer.Write(HostileDisparityBytes(HostileCase::kGood, 16, 8, 3.0)));

  DisparityImage_ m;
  ASSERT_TRUE(testing::TakeWithin(reader, m, std::chrono::seconds(10)));
  EXPECT_EQ(m.header().stamp().sec(), 3);
  EXPECT_EQ(m.image().width(), 16u);
  EXPECT_EQ(reader.malformed(), 4u);
  EXPECT_EQ(reader.oversized(), 1u);
  EXPECT_FALSE(reader.Take(m));  // nothing else, and nothing left stuck
}

}  // namespace
}  // namespace xhmap::dds
