#include "services/obstacle/frame_processor.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "services/common/grid_messages/grid_messages.h"
#include "services/common/service/diagnostics.h"

namespace xhmap::obstacle {

namespace {

tracking::Detection ToTrackerDetection(const xh::Detection& d) {
  tracking::Detection t;
  t.u_px = d.u_px;
  t.d_px = d.disparity_px;
  t.width_m = d.width_m;
  t.depth_m = d.depth_extent_m;
  t.pixel_count = static_cast<int>(d.pixel_count);
  return t;
}

}  // namespace

double LowestCountedDisparityPx(const ObstacleServiceOptions& options) {
  const xh::PipelineOptions& p = options.pipeline;
  double lowest = p.xh_map.min_disparity_px - 0.5 * p.xh_map.bin_width_px;
  if (p.floor_mode == xh::FloorMode::kOnline) {
    lowest = std::min(lowest, p.online.min_disparity_px - 0.5 * p.online.level_width_px);
  }
  const xh::CalibrationOptions& fit = options.calibration.fit;
  lowest = std::min(lowest, fit.min_disparity_px - 0.5 * fit.level_width_px);
  // The stages compare in float: one float step down keeps the bound below
  // every value they count.
  return std::nextafter(static_cast<float>(lowest), -1.0f);
}

FrameProcessor::FrameProcessor(const ObstacleServiceOptions& options)
    : publish_xhmap_(options.publish_xhmap),
      publish_tracks_(options.publish_tracks),
      publish_disc_map_(options.publish_disc_map),
      disc_map_options_(options.disc_map),
      tilt_timeout_s_(options.tilt_timeout_s),
      tilt_latency_s_(options.tilt_latency_s),
      calibrated_tilt_{options.pipeline.calibration.roll_rad,
                       options.pipeline.calibration.pitch_rad},
      pipeline_(options.pipeline),
      tracker_(options.tracking) {
  pictures::ValidateDiscMapOptions(disc_map_options_);
  header_.frame_id(options.frame_id);
  detections_.reserve(static_cast<std::size_t>(options.tracking.max_detections));
  // At most max_tracks are confirmed at once; reserving them keeps a new
  // obstacle from growing the sequence mid-run.
  tracks_msg_.obstacles().reserve(static_cast<std::size_t>(options.tracking.max_tracks));
  refusal_.reserve(256);
}

TiltPairing FrameProcessor::PairTilt(double stamp_s) const {
  return obstacle::PairTilt(tilt_history_, stamp_s, tilt_timeout_s_, calibrated_tilt_,
                            tilt_latency_s_);
}

FrameOutcome FrameProcessor::Process(const cv::Mat& disparity,
                                     const geometry::StereoIntrinsics& geometry, double stamp_s) {
  tilt_ = PairTilt(stamp_s);
  if (!tilt_.live) ++stale_tilt_frames_;
  const xh::PipelineResult* result = nullptr;
  try {
    result = &pipeline_.Process(disparity, geometry, tilt_.tilt);
  } catch (const std::exception& e) {
    // Only a frame the pipeline cannot use gets here, off the normal path
    // (the exception itself is allocated).
    ++refused_frames_;
    refusal_ = e.what();
    return FrameOutcome::kRefused;
  }
  roll_compensation_rad_ = result->stats.roll_compensation_rad;
  roll_residual_rad_ = result->stats.roll_residual_rad;
  roll_from_floor_ = result->stats.roll_from_floor;
  service::SetStamp(header_.stamp(), stamp_s);
  grid::ToOccupancyGridMessage(result->grid, header_, grid_msg_);
  if (publish_xhmap_) grid::ToXHMapMessage(result->xh_map, geometry, header_, xhmap_msg_);
  if (publish_disc_map_) {
    pictures::RenderDiscMap(result->xh_map,
                            {geometry.focal_px, geometry.baseline_m, geometry.cx_px},
                            disc_map_options_, disc_map_);
    ToMonoImageMessage(disc_map_, header_, disc_map_msg_);
  }

  detections_.clear();
  for (const auto& d : result->detections) {
    if (detections_.size() == detections_.capacity()) break;
    detections_.push_back(ToTrackerDetection(d));
  }
  tracker_result_ = tracker_.Step(stamp_s, geometry, detections_);
  if (tracker_result_.status != tracking::FrameStatus::kOk) ++tracker_refused_frames_;
  if (tracker_result_.reset) ++tracker_resets_;
  track_births_ += static_cast<std::uint64_t>(tracker_result_.born);
  track_deaths_ += static_cast<std::uint64_t>(tracker_result_.deleted);
  if (publish_tracks_) ToObstacleArrayMessage(tracker_.tracks(), header_, tracks_msg_);
  ++frames_;
  return FrameOutcome::kPublished;
}

}  // namespace xhmap::obstacle
