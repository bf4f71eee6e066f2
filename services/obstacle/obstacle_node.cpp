#include "services/obstacle/obstacle_node.h"

#include <cstdio>
#include <iostream>

#include "services/common/dds/environment.h"
#include "services/obstacle/xh/xh_options.h"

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

ObstacleNode::ObstacleNode(const service::DdsOptions& dds, const ObstacleServiceOptions& options)
    : options_(options),
      pipeline_(options.pipeline),
      tracker_(options.tracking),
      participant_(service::ResolveParticipantOptions(dds, "xhmap_obstacles")),
      disparity_reader_(participant_, dds::TopicName(dds.ros_namespace, "stereo/disparity"),
                        "sensor_data"),
      imu_reader_(participant_, dds::TopicName(dds.ros_namespace, "tilt/imu"), "sensor_data"),
      grid_writer_(participant_, dds::TopicName(dds.ros_namespace, "obstacles/grid"), "map"),
      xhmap_writer_(participant_, dds::TopicName(dds.ros_namespace, "obstacles/xhmap"), "default"),
      tracks_writer_(participant_, dds::TopicName(dds.ros_namespace, "obstacles/tracks"),
                     "default"),
      diagnostics_(participant_, dds::TopicName(dds.ros_namespace, "diagnostics"),
                   "xhmap_obstacles", "obstacles"),
      last_report_(std::chrono::steady_clock::now()) {
  header_.frame_id(options.frame_id);
  detections_.reserve(static_cast<std::size_t>(options.tracking.max_detections));
}

void ObstacleNode::CountBad(BadSample kind, const char* topic) {
  auto& counts = std::string(topic) == "imu" ? bad_imu_ : bad_disparity_;
  ++counts[static_cast<int>(kind)];
  dds::Log().Warn(std::string("bad_") + topic + "_" + ToString(kind),
                  std::string("dropped a bad ") + topic + " sample: " + ToString(kind));
}

void ObstacleNode::DrainImu() {
  while (imu_reader_.Take(imu_)) {
    xh::Tilt tilt;
    double stamp = 0.0;
    BadSample bad = StampSeconds(imu_.header().stamp(), stamp);
    if (bad == BadSample::kNone) bad = TiltFromImu(imu_, tilt);
    if (bad != BadSample::kNone) {
      CountBad(bad, "imu");
      continue;
    }
    tilt_history_.Add(stamp, tilt);
  }
}

bool ObstacleNode::TakeFrame(cv::Mat& view, xh::FrameGeometry& geometry, double& stamp_s) {
  bool have = false;
  // Take everything waiting; keep the newest valid frame (the others are
  // dropped: processing the latest keeps latency bounded).
  int slot = 1 - current_;
  while (disparity_reader_.Take(disparity_[slot])) {
    double stamp = 0.0;
    xh::FrameGeometry g;
    cv::Mat v;
    const BadSample bad = ViewDisparity(disparity_[slot], options_.cx_px, options_.cy_px, v, g);
    if (bad != BadSample::kNone) {
      CountBad(bad, "disparity");
      continue;
    }
    StampSeconds(disparity_[slot].header().stamp(), stamp);
    if (have) ++dropped_;
    have = true;
    view = v;
    geometry = g;
    stamp_s = stamp;
    current_ = slot;
    slot = 1 - slot;
  }
  return have;
}

void ObstacleNode::ProcessFrame(const cv::Mat& view, const xh::FrameGeometry& geometry,
                                double stamp_s) {
  const auto start = std::chrono::steady_clock::now();
  xh::Tilt tilt;
  double tilt_stamp = 0.0;
  const xh::FloorCalibration& cal = options_.pipeline.calibration;
  if (tilt_history_.At(stamp_s, tilt, tilt_stamp) &&
      stamp_s - tilt_stamp <= options_.tilt_timeout_s) {
    last_tilt_age_s_ = stamp_s - tilt_stamp;
    last_tilt_stale_ = false;
  } else {
    // No usable IMU: run on the tilt the floor was calibrated at.
    tilt = xh::Tilt{cal.roll_rad, cal.pitch_rad};
    last_tilt_age_s_ = tilt_history_.size() > 0 ? stamp_s - tilt_stamp : -1.0;
    last_tilt_stale_ = true;
    ++stale_tilt_frames_;
  }
  const xh::PipelineResult* result = nullptr;
  try {
    result = &pipeline_.Process(view, geometry, tilt);
  } catch (const std::exception& e) {
    ++pipeline_errors_;
    dds::Log().Warn("pipeline", std::string("frame refused by the pipeline: ") + e.what());
    return;
  }
  service::SetStamp(header_.stamp(), stamp_s);
  ToOccupancyGridMessage(result->grid, header_, grid_msg_);
  grid_writer_.Write(grid_msg_);
  if (options_.publish_xhmap) {
    ToXHMapMessage(result->xh_map, geometry, header_, xhmap_msg_);
    xhmap_writer_.Write(xhmap_msg_);
  }
  detections_.clear();
  for (const auto& d : result->detections) {
    if (detections_.size() == detections_.capacity()) break;
    detections_.push_back(ToTrackerDetection(d));
  }
  tracker_.Step(stamp_s,
                ukf::StereoIntrinsics{geometry.focal_px, geometry.baseline_m, geometry.cx_px},
                detections_);
  if (options_.publish_tracks) {
    ToObstacleArrayMessage(tracker_.tracks(), header_, tracks_msg_);
    tracks_writer_.Write(tracks_msg_);
  }
  ++frames_;
  const auto end = std::chrono::steady_clock::now();
  processing_sum_s_ += std::chrono::duration<double>(end - start).count();
  latency_sum_s_ += service::WallTime() - stamp_s;
  ++latency_count_;
}

int ObstacleNode::Run(dds::StopSignal& stop) {
  stop.OnStop([this] { disparity_reader_.Interrupt(); });
  cv::Mat view;
  xh::FrameGeometry geometry;
  double stamp = 0.0;
  while (!stop.stopped()) {
    disparity_reader_.Wait(std::chrono::milliseconds(100));
    DrainImu();
    if (TakeFrame(view, geometry, stamp)) ProcessFrame(view, geometry, stamp);
    const auto now = std::chrono::steady_clock::now();
    if (diagnostics_.Due(now)) ReportDiagnostics(now);
  }
  return 0;
}

int ObstacleNode::Calibrate(dds::StopSignal& stop) {
  stop.OnStop([this] { disparity_reader_.Interrupt(); });
  const auto& run = options_.calibration;
  xh::FloorCalibrator calibrator(run.fit);
  cv::Mat view;
  xh::FrameGeometry geometry;
  double stamp = 0.0;
  xh::Tilt tilt;
  double tilt_sum_roll = 0.0, tilt_sum_pitch = 0.0;
  int tilt_count = 0;
  while (!stop.stopped() && calibrator.frames() < run.frames) {
    disparity_reader_.Wait(std::chrono::milliseconds(200));
    DrainImu();
    if (!TakeFrame(view, geometry, stamp)) continue;
    double tilt_stamp = 0.0;
    if (tilt_history_.At(stamp, tilt, tilt_stamp)) {
      tilt_sum_roll += tilt.roll_rad;
      tilt_sum_pitch += tilt.pitch_rad;
      ++tilt_count;
    }
    calibrator.AddFrame(view);
    const int done = calibrator.frames();
    const int width = 40, filled = done * width / run.frames;
    std::fprintf(stderr, "\rcalibrating [%.*s%*s] %d/%d frames", filled,
                 "========================================", width - filled, "", done, run.frames);
  }
  std::fprintf(stderr, "\n");
  if (calibrator.frames() < run.frames) {
    std::cerr << "xhmap-obstacles: calibration stopped after " << calibrator.frames()
              << " frames\n";
    return 1;
  }
  const xh::Tilt at = tilt_count > 0
                          ? xh::Tilt{tilt_sum_roll / tilt_count, tilt_sum_pitch / tilt_count}
                          : xh::Tilt{};
  const xh::CalibrationResult result = calibrator.Finish(geometry, at);
  if (result.status != xh::CalibrationStatus::kOk) {
    std::cerr << "xhmap-obstacles: calibration failed: " << result.message << "\n";
    return 1;
  }
  const auto& c = result.calibration;
  std::printf(
      "floor: base %.2f rows at d = %.2f px, increment %.3f rows/px, spread %.2f rows\n"
      "quality: %d of %d levels on the line (%.0f%%), rms %.2f rows, floor pixels %.0f%%\n"
      "tilt at calibration: roll %.2f deg, pitch %.2f deg (%s)\n",
      c.band.base_row_px, c.band.reference_disparity_px, c.band.increment_rows_per_px,
      c.band.spread_rows, c.inlier_levels, c.levels_used, 100.0 * c.inlier_fraction,
      c.rms_residual_rows, 100.0 * c.floor_pixel_fraction, at.roll_rad * 180.0 / M_PI,
      at.pitch_rad * 180.0 / M_PI, tilt_count > 0 ? "from the IMU" : "no IMU: assumed level");
  xh::SaveFloorCalibration(run.output_path, c);
  std::printf("wrote %s\n", run.output_path.c_str());
  return 0;
}

void ObstacleNode::ReportDiagnostics(std::chrono::steady_clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_report_).count();
  service::Status s;
  s.Add("rate_hz", dt > 0 ? (frames_ - frames_at_report_) / dt : 0.0);
  s.Add("frames", frames_);
  s.Add("dropped_frames", dropped_);
  s.Add("latency_ms", latency_count_ ? 1e3 * latency_sum_s_ / latency_count_ : 0.0);
  s.Add("processing_ms", latency_count_ ? 1e3 * processing_sum_s_ / latency_count_ : 0.0);
  s.Add("tilt_age_s", last_tilt_age_s_);
  s.Add("tilt", last_tilt_stale_ ? "stale: using calibrated tilt" : "live");
  s.Add("stale_tilt_frames", stale_tilt_frames_);
  std::uint64_t bad_total = 0;
  for (int k = 1; k < static_cast<int>(BadSample::kCount); ++k) {
    const auto kind = static_cast<BadSample>(k);
    if (bad_disparity_[k]) s.Add(std::string("bad_disparity_") + ToString(kind), bad_disparity_[k]);
    if (bad_imu_[k]) s.Add(std::string("bad_imu_") + ToString(kind), bad_imu_[k]);
    bad_total += bad_disparity_[k] + bad_imu_[k];
  }
  s.Add("bad_samples", bad_total);
  s.Add("pipeline_errors", pipeline_errors_);
  s.Add("samples_lost", participant_.events().samples_lost.load());
  s.Add("incompatible_qos", participant_.events().incompatible_qos.load());
  if (last_tilt_stale_) s.Raise(service::Level::kWarn, "tilt stale or missing: calibrated tilt");
  if (bad_total > 0) s.Raise(service::Level::kWarn, "bad samples dropped");
  if (frames_ == frames_at_report_) s.Raise(service::Level::kError, "no frames");
  diagnostics_.Publish(s, now);
  frames_at_report_ = frames_;
  latency_sum_s_ = processing_sum_s_ = 0.0;
  latency_count_ = 0;
  last_report_ = now;
}

}  // namespace xhmap::obstacle
