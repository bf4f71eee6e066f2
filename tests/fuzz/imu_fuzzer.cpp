// Bytes of an rt/tilt/imu sample: deserialization, then what the obstacle
// service (TiltFromImu, StampSeconds) and the Python listener (Flatten)
// make of it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "ImuPubSubTypes.h"
#include "clients/python/native/listener_conversions.h"
#include "services/common/dds/checked_type.h"
#include "services/common/geometry/angles.h"
#include "services/obstacle/obstacle_conversions.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  xhmap::listener::ImuSample sample;
  if (xhmap::dds::DeserializeBytes<sensor_msgs::msg::dds_::Imu_PubSubType>(
          data, size, sample.message, xhmap::fuzz::kMaxSampleBytes) != xhmap::dds::Received::kOk) {
    return 0;
  }
  double stamp_s = 0.0;
  if (xhmap::obstacle::StampSeconds(sample.message.header().stamp(), stamp_s) ==
      xhmap::obstacle::BadSample::kNone) {
    XHMAP_FUZZ_CHECK(std::isfinite(stamp_s) && stamp_s >= 0.0);
  }
  xhmap::geometry::RollPitch tilt;
  if (xhmap::obstacle::TiltFromImu(sample.message, tilt) == xhmap::obstacle::BadSample::kNone) {
    // Z-Y-X angles of a unit quaternion; a little slack for rounding.
    constexpr double kSlack = 1e-9;
    XHMAP_FUZZ_CHECK(std::isfinite(tilt.roll_rad) &&
                     std::abs(tilt.roll_rad) <= xhmap::geometry::kPi + kSlack);
    XHMAP_FUZZ_CHECK(std::isfinite(tilt.pitch_rad) &&
                     std::abs(tilt.pitch_rad) <= xhmap::geometry::kPi / 2 + kSlack);
  }
  xhmap::listener::Flatten(sample);
  xhmap::fuzz::Keep(std::strlen(sample.view.header.frame_id));
  XHMAP_FUZZ_CHECK(sample.view.orientation[3] == sample.message.orientation().w() ||
                   std::isnan(sample.view.orientation[3]));
  return 0;
}
