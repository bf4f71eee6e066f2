#ifndef XHMAP_OBSTACLE_FRAME_PROCESSOR_H_
#define XHMAP_OBSTACLE_FRAME_PROCESSOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ImagePubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "XHMapPubSubTypes.h"
#include "services/obstacle/obstacle_conversions.h"
#include "services/obstacle/obstacle_options.h"
#include "services/obstacle/tilt_history.h"
#include "services/obstacle/tracking/tracker.h"
#include "services/obstacle/xh/pipeline.h"

namespace xhmap::obstacle {

enum class FrameOutcome {
  kPublished,  // the messages hold this frame
  kRefused,    // the pipeline refused the frame; the messages are unchanged
};

// The lowest disparity [px] a stage of the service can count, rounded down:
// the XH map's lowest bin edge, the online ground fit's lowest level edge
// (floor mode online) and the floor calibration's lowest level edge
// (--calibrate). Lower pixels never change a result, valid or not.
double LowestCountedDisparityPx(const ObstacleServiceOptions& options);

// The per-frame work of the obstacle service, without DDS: pairs each
// validated disparity frame with the tilt, runs the XH-map pipeline and the
// tracker and fills the grid, XH-map and tracks messages, reusing their
// buffers. After the first frames of a size (the warm-up), Process does not
// allocate: every work array and message sequence is reserved or reused.
class FrameProcessor {
 public:
  // Throws std::invalid_argument for pipeline or tracker options they refuse.
  explicit FrameProcessor(const ObstacleServiceOptions& options);

  // A validated IMU sample.
  void AddTilt(double stamp_s, const geometry::RollPitch& tilt) {
    tilt_history_.Add(stamp_s, tilt);
  }
  // One with the IMU's roll rate [rad/s].
  void AddTilt(double stamp_s, const geometry::RollPitch& tilt, double roll_rate_radps) {
    TiltHistory::Entry e;
    e.stamp_s = stamp_s;
    e.tilt = tilt;
    e.has_roll_rate = true;
    e.roll_rate_radps = roll_rate_radps;
    tilt_history_.Add(e);
  }
  // IMU samples held for pairing (at most TiltHistory::kCapacity).
  std::size_t tilt_samples() const { return tilt_history_.size(); }

  // The tilt a frame stamped 'stamp_s' is processed with: the newest IMU
  // sample not after it if at most tilt_timeout_s older (its roll carried
  // to the frame time with its rate and tilt_latency_s when it has one),
  // else the tilt the floor was calibrated at.
  TiltPairing PairTilt(double stamp_s) const;

  // Runs one frame ('disparity' as ViewDisparity gives it). The XH-map,
  // tracks and disc map messages are filled only when publish_xhmap /
  // publish_tracks / publish_disc_map.
  FrameOutcome Process(const cv::Mat& disparity, const geometry::StereoIntrinsics& geometry,
                       double stamp_s);

  const nav_msgs::msg::dds_::OccupancyGrid_& grid_message() const { return grid_msg_; }
  const xhmap_msgs::msg::dds_::XHMap_& xhmap_message() const { return xhmap_msg_; }
  const xhmap_msgs::msg::dds_::ObstacleArray_& tracks_message() const { return tracks_msg_; }
  const sensor_msgs::msg::dds_::Image_& disc_map_message() const { return disc_map_msg_; }
  // The paper's grey-level obstacle map of the last frame (publish_disc_map).
  const cv::Mat& disc_map() const { return disc_map_; }

  // Of the last Process call.
  const TiltPairing& tilt() const { return tilt_; }
  // Roll rotation the pipeline applied [rad] (measured minus calibrated).
  double roll_compensation_rad() const { return roll_compensation_rad_; }
  // The floor's residual roll the pipeline added to the IMU roll [rad], and
  // whether it did (else the roll was the IMU's alone).
  double roll_residual_rad() const { return roll_residual_rad_; }
  bool roll_from_floor() const { return roll_from_floor_; }
  const tracking::FrameResult& tracker_result() const { return tracker_result_; }
  // The pipeline and its result of the last published frame (for pictures).
  const xh::Pipeline& pipeline() const { return pipeline_; }
  const xh::PipelineResult& pipeline_result() const { return pipeline_.result(); }
  // Every live track, tentative ones included (see tracking::Tracker).
  const std::vector<tracking::TrackedObstacle>& tracks() const { return tracker_.tracks(); }
  // Why the last refused frame was refused.
  const std::string& refusal() const { return refusal_; }

  // Counts since construction.
  std::uint64_t frames() const { return frames_; }
  std::uint64_t stale_tilt_frames() const { return stale_tilt_frames_; }
  std::uint64_t refused_frames() const { return refused_frames_; }
  // Frames the tracker did not take (time going back, bad camera).
  std::uint64_t tracker_refused_frames() const { return tracker_refused_frames_; }
  // Times the tracker started again after the clock jumped back.
  std::uint64_t tracker_resets() const { return tracker_resets_; }
  // Tracks started and deleted.
  std::uint64_t track_births() const { return track_births_; }
  std::uint64_t track_deaths() const { return track_deaths_; }

 private:
  bool publish_xhmap_;
  bool publish_tracks_;
  bool publish_disc_map_;
  pictures::DiscMapOptions disc_map_options_;
  double tilt_timeout_s_;
  double tilt_latency_s_;
  geometry::RollPitch calibrated_tilt_;
  xh::Pipeline pipeline_;
  tracking::Tracker tracker_;
  TiltHistory tilt_history_;

  std_msgs::msg::dds_::Header_ header_;
  nav_msgs::msg::dds_::OccupancyGrid_ grid_msg_;
  xhmap_msgs::msg::dds_::XHMap_ xhmap_msg_;
  xhmap_msgs::msg::dds_::ObstacleArray_ tracks_msg_;
  cv::Mat disc_map_;
  sensor_msgs::msg::dds_::Image_ disc_map_msg_;
  std::vector<tracking::Detection> detections_;

  TiltPairing tilt_;
  double roll_compensation_rad_ = 0.0;
  double roll_residual_rad_ = 0.0;
  bool roll_from_floor_ = false;
  tracking::FrameResult tracker_result_;
  std::string refusal_;
  std::uint64_t frames_ = 0;
  std::uint64_t stale_tilt_frames_ = 0;
  std::uint64_t refused_frames_ = 0;
  std::uint64_t tracker_refused_frames_ = 0;
  std::uint64_t tracker_resets_ = 0;
  std::uint64_t track_births_ = 0;
  std::uint64_t track_deaths_ = 0;
};

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_FRAME_PROCESSOR_H_
