#include "services/obstacle/detect_recording.h"

#include <limits>

#include "services/common/dds/checked_type.h"

namespace xhmap::obstacle {

namespace {

constexpr char kDisparityTopic[] = "/stereo/disparity";
constexpr char kImuTopic[] = "/tilt/imu";

// The largest serialized sample taken: a frame of the largest size the
// limits allow, 4 bytes a pixel, plus room for the header and fields.
std::uint32_t MaxSampleBytes(const FrameLimits& limits) {
  const std::uint64_t bytes =
      std::uint64_t{limits.max_width_px} * limits.max_height_px * 4 + (std::uint64_t{1} << 16);
  return static_cast<std::uint32_t>(
      std::min<std::uint64_t>(bytes, std::numeric_limits<std::uint32_t>::max()));
}

}  // namespace

bool IsRecordedTopic(const std::string& topic, const std::string& name) {
  if (topic == name) return true;
  return topic.size() > name.size() && topic.front() == '/' &&
         topic.compare(topic.size() - name.size(), name.size(), name) == 0;
}

RecordingFrames::RecordingFrames(const std::string& path, double cx_px, double cy_px,
                                 const FrameLimits& limits, double lowest_counted_px)
    : reader_(path),
      cx_px_(cx_px),
      cy_px_(cy_px),
      limits_(limits),
      lowest_counted_px_(lowest_counted_px) {}

std::uint64_t RecordingFrames::bad_total() const {
  std::uint64_t total = 0;
  for (const std::uint64_t n : bad_) total += n;
  return total;
}

bool RecordingFrames::Next(cv::Mat& view, geometry::StereoIntrinsics& geometry, double& stamp_s,
                           const TiltSink& tilt) {
  const std::uint32_t max_bytes = MaxSampleBytes(limits_);
  while (reader_.Next(message_)) {
    const std::string& topic = message_.channel->topic;
    if (IsRecordedTopic(topic, kImuTopic)) {
      const dds::Received r = dds::DeserializeBytes<sensor_msgs::msg::dds_::Imu_PubSubType>(
          message_.data.data(), message_.data.size(), imu_, max_bytes);
      if (r != dds::Received::kOk) {
        Count(r == dds::Received::kOversized ? BadSample::kOversized : BadSample::kMalformed);
        continue;
      }
      double stamp = 0.0;
      geometry::RollPitch t;
      BadSample bad = StampSeconds(imu_.header().stamp(), stamp);
      if (bad == BadSample::kNone) bad = TiltFromImu(imu_, t);
      if (bad != BadSample::kNone) {
        Count(bad);
        continue;
      }
      ++imu_samples_;
      tilt(stamp, t);
      continue;
    }
    if (!IsRecordedTopic(topic, kDisparityTopic)) continue;
    const dds::Received r =
        dds::DeserializeBytes<stereo_msgs::msg::dds_::DisparityImage_PubSubType>(
            message_.data.data(), message_.data.size(), disparity_, max_bytes);
    if (r != dds::Received::kOk) {
      Count(r == dds::Received::kOversized ? BadSample::kOversized : BadSample::kMalformed);
      continue;
    }
    BadSample bad = ViewDisparity(disparity_, cx_px_, cy_px_, view, geometry, limits_);
    if (bad == BadSample::kNone) bad = StampSeconds(disparity_.header().stamp(), stamp_s);
    if (bad != BadSample::kNone) {
      Count(bad);
      continue;
    }
    DropBelowMinDisparity(disparity_.min_disparity(), lowest_counted_px_, view);
    return true;
  }
  return false;
}

}  // namespace xhmap::obstacle
