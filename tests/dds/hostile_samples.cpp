#include "tests/dds/hostile_samples.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include "services/common/dds/raw_bytes_type.h"

namespace xhmap::testing {
namespace {

using stereo_msgs::msg::dds_::DisparityImage_;
using stereo_msgs::msg::dds_::DisparityImage_PubSubType;

const std::pair<const char*, HostileCase> kCases[] = {
    {"good", HostileCase::kGood},
    {"bad_bool", HostileCase::kBadBool2},
    {"bad_bool3", HostileCase::kBadBool3},
    {"bad_bool255", HostileCase::kBadBool255},
    {"truncated", HostileCase::kTruncated},
    {"seq_overrun", HostileCase::kSequenceOverrun},
    {"bad_encapsulation", HostileCase::kBadEncapsulation},
    {"huge", HostileCase::kHuge},
    {"future", HostileCase::kFutureStamp},
    {"nan", HostileCase::kNaN},
    {"inf", HostileCase::kInf},
    {"empty", HostileCase::kEmptyImage},
};

// After image.data a disparity holds f, t, the valid window (four uint32
// and the bool, padded to 4) and three floats: 40 bytes when the data ends
// 4-aligned, as 32FC1 data does.
constexpr std::size_t kTailBytes = 40;
// do_rectify is 16 bytes before the end: 3 padding bytes and 12 of floats follow.
constexpr std::size_t kDoRectifyFromEnd = 16;

std::uint32_t ReadU32(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // little endian, as the samples are written on this machine
}

void SetStamp(DisparityImage_& m, double stamp_s) {
  const double sec = std::floor(stamp_s);
  for (auto* h : {&m.header(), &m.image().header()}) {
    h->stamp().sec(static_cast<std::int32_t>(sec));
    h->stamp().nanosec(static_cast<std::uint32_t>((stamp_s - sec) * 1e9));
    h->frame_id("camera");
  }
}

void FillFloats(DisparityImage_& m, float value) {
  m.f(value);
  m.t(value);
  m.min_disparity(value);
  m.max_disparity(value);
  m.delta_d(value);
  auto& data = m.image().data();
  for (std::size_t i = 0; i + 4 <= data.size(); i += 4) std::memcpy(&data[i], &value, 4);
}

}  // namespace

bool ParseHostileCase(const std::string& name, HostileCase& out) {
  for (const auto& [n, c] : kCases) {
    if (name == n) {
      out = c;
      return true;
    }
  }
  return false;
}

std::vector<std::string> HostileCaseNames() {
  std::vector<std::string> names;
  for (const auto& entry : kCases) names.emplace_back(entry.first);
  return names;
}

DisparityImage_ GoodDisparity(std::uint32_t width, std::uint32_t height, double stamp_s) {
  DisparityImage_ m;
  SetStamp(m, stamp_s);
  m.image().width(width);
  m.image().height(height);
  m.image().encoding("32FC1");
  m.image().is_bigendian(0);
  m.image().step(width * 4);
  m.image().data().resize(static_cast<std::size_t>(width) * height * 4);
  FillFloats(m, 20.0f);
  m.f(486.0f);
  m.t(0.12f);
  m.min_disparity(1.0f);
  m.max_disparity(64.0f);
  m.delta_d(1.0f / 16);
  m.valid_window().width(width);
  m.valid_window().height(height);
  return m;
}

std::vector<std::uint8_t> HostileDisparityBytes(HostileCase c, std::uint32_t width,
                                                std::uint32_t height, double stamp_s) {
  DisparityImage_ m = GoodDisparity(c == HostileCase::kHuge ? 8192 : width,
                                    c == HostileCase::kHuge ? 8192 : height, stamp_s);
  switch (c) {
    case HostileCase::kFutureStamp:
      SetStamp(m, std::numeric_limits<std::int32_t>::max());
      break;
    case HostileCase::kNaN:
      FillFloats(m, std::numeric_limits<float>::quiet_NaN());
      break;
    case HostileCase::kInf:
      FillFloats(m, std::numeric_limits<float>::infinity());
      break;
    case HostileCase::kEmptyImage:
      m.image().width(0);
      m.image().height(0);
      m.image().step(0);
      m.image().data().clear();
      break;
    default:
      break;
  }
  std::vector<std::uint8_t> bytes = dds::SerializeToBytes<DisparityImage_PubSubType>(m);
  const std::size_t n = bytes.size();
  const std::size_t data_count_at = n - kTailBytes - m.image().data().size() - 4;
  if (ReadU32(bytes, n - kDoRectifyFromEnd - 4) != m.valid_window().width() ||
      ReadU32(bytes, data_count_at) != m.image().data().size()) {
    throw std::logic_error("DisparityImage layout is not the one the hostile cases assume");
  }
  switch (c) {
    case HostileCase::kBadBool2:
      bytes[n - kDoRectifyFromEnd] = 2;
      break;
    case HostileCase::kBadBool3:
      bytes[n - kDoRectifyFromEnd] = 3;
      break;
    case HostileCase::kBadBool255:
      bytes[n - kDoRectifyFromEnd] = 255;
      break;
    case HostileCase::kTruncated:
      bytes.resize(n / 2);
      break;
    case HostileCase::kSequenceOverrun: {
      const std::uint32_t claim = static_cast<std::uint32_t>(n) * 4;
      std::memcpy(&bytes[data_count_at], &claim, 4);
      break;
    }
    case HostileCase::kBadEncapsulation:
      bytes[0] = 0x7f;
      bytes[1] = 0x7f;
      break;
    default:
      break;
  }
  return bytes;
}

std::vector<std::uint8_t> ImuBytes(double stamp_s, double w) {
  sensor_msgs::msg::dds_::Imu_ m;
  const double sec = std::floor(stamp_s);
  m.header().stamp().sec(static_cast<std::int32_t>(sec));
  m.header().stamp().nanosec(static_cast<std::uint32_t>((stamp_s - sec) * 1e9));
  m.header().frame_id("imu");
  m.orientation().w(w);
  return dds::SerializeToBytes<sensor_msgs::msg::dds_::Imu_PubSubType>(m);
}

}  // namespace xhmap::testing
