#include "services/obstacle/obstacle_node.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "services/common/dds/environment.h"
#include "services/common/dds/topic_limits.h"
#include "services/common/geometry/angles.h"
#include "services/obstacle/xh/xh_options.h"

namespace xhmap::obstacle {

dds::ReaderLimits DisparityReaderLimits(const InputLimits& limits) {
  dds::ReaderLimits r;
  // 4 bytes a pixel (32FC1) and a step of up to a row's padding more.
  r.max_sample_bytes =
      dds::SampleBytes(std::uint64_t{limits.frame.max_width_px} * limits.frame.max_height_px * 4);
  r.max_samples = limits.max_queued_frames;
  r.max_writers = limits.max_writers;
  r.share_memory = true;  // the camera's maps come through its shared pool
  return r;
}

dds::ReaderLimits ImuReaderLimits(const InputLimits& limits) {
  dds::ReaderLimits r;
  r.max_sample_bytes = dds::kImuMaxSampleBytes;
  r.max_samples = limits.max_queued_imu_samples;
  r.max_writers = limits.max_writers;
  return r;
}

ObstacleNode::ObstacleNode(const service::DdsOptions& dds, const ObstacleServiceOptions& options)
    : options_(options),
      dds_(dds),
      processor_(options),
      lowest_counted_px_(LowestCountedDisparityPx(options)),
      participant_(service::ResolveParticipantOptions(dds, "xhmap_obstacles")),
      graph_(participant_, dds::NodeNamespace(dds.ros_namespace), "obstacles"),
      grid_writer_(participant_, dds::TopicName(dds.ros_namespace, "obstacles/grid"), "map"),
      xhmap_writer_(participant_, dds::TopicName(dds.ros_namespace, "obstacles/xhmap"), "default"),
      tracks_writer_(participant_, dds::TopicName(dds.ros_namespace, "obstacles/tracks"),
                     "default"),
      disc_map_writer_(participant_, dds::TopicName(dds.ros_namespace, dds::kDiscMapTopic),
                       "default"),
      diagnostics_(participant_, dds::TopicName(dds.ros_namespace, "diagnostics"),
                   "xhmap_obstacles", "obstacles"),
      inputs_(std::make_unique<Inputs>(participant_, dds, options.limits)),
      last_report_(std::chrono::steady_clock::now()) {}

ObstacleNode::Inputs::Inputs(dds::Participant& participant, const service::DdsOptions& dds,
                             const InputLimits& limits)
    : disparity(participant, dds::TopicName(dds.ros_namespace, "stereo/disparity"), "sensor_data",
                DisparityReaderLimits(limits)),
      imu(participant, dds::TopicName(dds.ros_namespace, "tilt/imu"), "sensor_data",
          ImuReaderLimits(limits)) {}

void ObstacleNode::InterruptInputs() {
  std::lock_guard<std::mutex> lock(inputs_mutex_);
  inputs_->disparity.Interrupt();
  inputs_->imu.Interrupt();
}

void ObstacleNode::KeepMemoryBounded() {
  const double resident_mb = service::ResidentMegabytes();
  if (resident_mb <= options_.limits.max_resident_mb) return;
  {
    std::lock_guard<std::mutex> lock(inputs_mutex_);
    inputs_.reset();  // the old readers go first: their topics are reused
    inputs_ = std::make_unique<Inputs>(participant_, dds_, options_.limits);
  }
  ++reader_resets_;
  char text[160];
  std::snprintf(text, sizeof text,
                "resident memory %.0f MB over obstacle.limits.max_resident_mb (%.0f MB): readers "
                "made again, freeing what remote writers left behind",
                resident_mb, options_.limits.max_resident_mb);
  dds::Log().Warn("reader_reset", text);
}

void ObstacleNode::CountBad(BadSample kind, const char* topic, std::uint64_t count) {
  auto& counts = std::string(topic) == "imu" ? bad_imu_ : bad_disparity_;
  counts[static_cast<int>(kind)] += count;
  dds::Log().Warn(std::string("bad_") + topic + "_" + ToString(kind),
                  std::string("dropped a bad ") + topic + " sample: " + ToString(kind));
}

template <typename Reader>
void ObstacleNode::CountDropped(const Reader& reader, const char* topic, ReaderDrops& seen) {
  const std::uint64_t malformed = reader.malformed(), oversized = reader.oversized();
  if (malformed > seen.malformed)
    CountBad(BadSample::kMalformed, topic, malformed - seen.malformed);
  if (oversized > seen.oversized)
    CountBad(BadSample::kOversized, topic, oversized - seen.oversized);
  seen = {malformed, oversized};
}

void ObstacleNode::DrainImu() {
  const double now = service::WallTime();
  while (inputs_->imu.Take(imu_)) {
    geometry::RollPitch tilt;
    double stamp = 0.0;
    BadSample bad =
        StampNotAhead(imu_.header().stamp(), now, options_.limits.max_stamp_ahead_s, stamp);
    if (bad == BadSample::kNone) bad = TiltFromImu(imu_, tilt);
    if (bad != BadSample::kNone) {
      CountBad(bad, "imu");
      continue;
    }
    double roll_rate = 0.0;
    if (RollRateFromImu(imu_, roll_rate)) {
      processor_.AddTilt(stamp, tilt, roll_rate);
    } else {
      processor_.AddTilt(stamp, tilt);
    }
  }
  CountDropped(inputs_->imu, "imu", imu_drops_);
}

bool ObstacleNode::TakeFrame(cv::Mat& view, geometry::StereoIntrinsics& geometry, double& stamp_s) {
  bool have = false;
  // Take everything waiting; keep the newest valid frame (the others are
  // dropped: processing the latest keeps latency bounded).
  int slot = 1 - current_;
  const double now = service::WallTime();
  while (inputs_->disparity.Take(disparity_[slot])) {
    double stamp = 0.0;
    geometry::StereoIntrinsics g;
    cv::Mat v;
    BadSample bad = ViewDisparity(disparity_[slot], options_.cx_px, options_.cy_px, v, g,
                                  options_.limits.frame);
    if (bad == BadSample::kNone) {
      bad = StampNotAhead(disparity_[slot].header().stamp(), now, options_.limits.max_stamp_ahead_s,
                          stamp);
    }
    if (bad != BadSample::kNone) {
      CountBad(bad, "disparity");
      continue;
    }
    DropBelowMinDisparity(disparity_[slot].min_disparity(), lowest_counted_px_, v);
    if (have) ++dropped_;
    have = true;
    view = v;
    geometry = g;
    stamp_s = stamp;
    current_ = slot;
    slot = 1 - slot;
  }
  CountDropped(inputs_->disparity, "disparity", disparity_drops_);
  return have;
}

void ObstacleNode::ProcessFrame(const cv::Mat& view, const geometry::StereoIntrinsics& geometry,
                                double stamp_s) {
  const auto start = std::chrono::steady_clock::now();
  if (processor_.Process(view, geometry, stamp_s) == FrameOutcome::kRefused) {
    dds::Log().Warn("pipeline", "frame refused by the pipeline: " + processor_.refusal());
    return;
  }
  grid_writer_.Write(processor_.grid_message());
  if (options_.publish_xhmap) xhmap_writer_.Write(processor_.xhmap_message());
  if (options_.publish_tracks) tracks_writer_.Write(processor_.tracks_message());
  if (options_.publish_disc_map) disc_map_writer_.Write(processor_.disc_map_message());
  const auto end = std::chrono::steady_clock::now();
  processing_sum_s_ += std::chrono::duration<double>(end - start).count();
  latency_sum_s_ += service::WallTime() - stamp_s;
  ++latency_count_;
}

int ObstacleNode::Run(dds::StopSignal& stop) {
  const auto interrupt = stop.OnStop([this] { InterruptInputs(); });
  cv::Mat view;
  geometry::StereoIntrinsics geometry;
  double stamp = 0.0;
  while (!stop.stopped()) {
    inputs_->disparity.Wait(std::chrono::milliseconds(100));
    DrainImu();
    if (TakeFrame(view, geometry, stamp)) ProcessFrame(view, geometry, stamp);
    const auto now = std::chrono::steady_clock::now();
    // A tilt stream that comes back or goes stale is reported at once.
    if (diagnostics_.Due(now, processor_.tilt().live != reported_tilt_live_)) {
      KeepMemoryBounded();
      ReportDiagnostics(now);
    }
  }
  return 0;
}

namespace {

// How long --calibrate waits for a tilt stream before its first frame. A
// tilt service can be discovered seconds after the camera (participants
// announce themselves every 3 s by default); without the wait its samples
// would miss the first frames, or all of them.
constexpr std::chrono::milliseconds kTiltDiscoveryWait{4000};

}  // namespace

int ObstacleNode::Calibrate(dds::StopSignal& stop) {
  const auto interrupt = stop.OnStop([this] { InterruptInputs(); });
  const auto& run = options_.calibration;
  std::fprintf(stderr, "waiting up to %.0f s for a tilt stream on rt/tilt/imu\n",
               kTiltDiscoveryWait.count() / 1000.0);
  const auto tilt_deadline = std::chrono::steady_clock::now() + kTiltDiscoveryWait;
  while (!stop.stopped() && processor_.tilt_samples() == 0 &&
         std::chrono::steady_clock::now() < tilt_deadline) {
    inputs_->imu.Wait(std::chrono::milliseconds(100));
    DrainImu();
  }
  std::fprintf(stderr, "%s\n",
               processor_.tilt_samples() > 0 ? "tilt stream found"
                                             : "no tilt stream: calibrating without one");
  xh::FloorCalibrator calibrator(run.fit);
  cv::Mat view;
  geometry::StereoIntrinsics geometry;
  double stamp = 0.0;
  double roll_sum_rad = 0.0, pitch_sum_rad = 0.0;
  int paired = 0, skipped = 0;
  while (!stop.stopped() && calibrator.frames() < run.frames) {
    inputs_->disparity.Wait(std::chrono::milliseconds(200));
    DrainImu();
    if (!TakeFrame(view, geometry, stamp)) continue;
    const TiltPairing tilt = processor_.PairTilt(stamp);
    // With a tilt stream, a frame taken before its first sample is skipped
    // rather than used unpaired (at most 'frames' of them, so that clocks
    // that disagree cannot stall the calibration).
    if (tilt.age_s < 0.0 && processor_.tilt_samples() > 0 && skipped < run.frames) {
      ++skipped;
      continue;
    }
    if (tilt.live) {
      roll_sum_rad += tilt.tilt.roll_rad;
      pitch_sum_rad += tilt.tilt.pitch_rad;
      ++paired;
    }
    calibrator.AddFrame(view);
    const int done = calibrator.frames();
    const int width = 40, filled = done * width / run.frames;
    std::fprintf(stderr, "\rcalibrating [%.*s%*s] %d/%d frames", filled,
                 "========================================", width - filled, "", done, run.frames);
  }
  std::fprintf(stderr, "\n");
  if (skipped > 0) {
    std::fprintf(stderr, "skipped %d frames older than the first tilt sample\n", skipped);
  }
  if (calibrator.frames() < run.frames) {
    std::cerr << "xhmap-obstacles: calibration stopped after " << calibrator.frames()
              << " frames\n";
    return 1;
  }
  // Level when no frame had a live IMU sample: the pipeline then runs on
  // this tilt and never compensates.
  const geometry::RollPitch at =
      paired > 0 ? geometry::RollPitch{roll_sum_rad / paired, pitch_sum_rad / paired}
                 : geometry::RollPitch{};
  const xh::CalibrationResult result = calibrator.Finish(geometry, at);
  if (result.status != xh::CalibrationStatus::kOk) {
    std::cerr << "xhmap-obstacles: calibration failed: " << result.message << "\n";
    return 1;
  }
  const auto& c = result.calibration;
  std::printf(
      "floor: base %.2f rows at d = %.2f px, increment %.3f rows/px, spread %.2f rows\n"
      "quality: %d of %d levels on the line (%.0f%%), rms %.2f rows, floor pixels %.0f%%\n",
      c.band.base_row_px, c.band.reference_disparity_px, c.band.increment_rows_per_px,
      c.band.spread_rows, c.inlier_levels, c.levels_used, 100.0 * c.inlier_fraction,
      c.rms_residual_rows, 100.0 * c.floor_pixel_fraction);
  if (paired > 0) {
    std::printf(
        "tilt at calibration: roll %.3f deg, pitch %.3f deg, measured: mean IMU tilt of %d of "
        "%d frames\n",
        geometry::DegreesFromRadians(c.roll_rad), geometry::DegreesFromRadians(c.pitch_rad), paired,
        calibrator.frames());
  } else {
    std::printf(
        "tilt at calibration: roll %.3f deg, pitch %.3f deg, assumed level: no live IMU sample "
        "on rt/tilt/imu\n",
        geometry::DegreesFromRadians(c.roll_rad), geometry::DegreesFromRadians(c.pitch_rad));
  }
  xh::SaveFloorCalibration(run.output_path, c);
  std::printf("wrote %s\n", run.output_path.c_str());
  return 0;
}

void ObstacleNode::ReportDiagnostics(std::chrono::steady_clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_report_).count();
  service::Status s;
  const std::uint64_t frames = processor_.frames();
  const TiltPairing& tilt = processor_.tilt();
  s.Add("rate_hz", dt > 0 ? (frames - frames_at_report_) / dt : 0.0);
  s.Add("frames", frames);
  s.Add("dropped_frames", dropped_);
  s.Add("latency_ms", latency_count_ ? 1e3 * latency_sum_s_ / latency_count_ : 0.0);
  s.Add("processing_ms", latency_count_ ? 1e3 * processing_sum_s_ / latency_count_ : 0.0);
  // Of the last frame: the tilt it was processed with and the roll
  // rotation that gave (measured minus calibrated roll).
  s.Add("tilt_age_s", tilt.age_s);
  s.Add("tilt", tilt.live ? "live" : "stale: using calibrated tilt");
  s.Add("roll_deg", geometry::DegreesFromRadians(tilt.tilt.roll_rad));
  s.Add("pitch_deg", geometry::DegreesFromRadians(tilt.tilt.pitch_rad));
  s.Add("roll_compensation_deg", geometry::DegreesFromRadians(processor_.roll_compensation_rad()));
  // The floor's share of that roll, and where the roll came from.
  s.Add("roll_residual_deg", geometry::DegreesFromRadians(processor_.roll_residual_rad()));
  s.Add("roll_source", processor_.roll_from_floor() ? "floor" : "imu");
  if (processor_.pipeline().options().floor_mode == xh::FloorMode::kProfile) {
    // Of the last frame: how far the ground profile saw the floor, its
    // segments, the disparity noise measured on it and the pixels the
    // depth fold gave back to the surfaces they were spread from.
    const xh::PipelineStats& p = processor_.pipeline_result().stats;
    s.Add("ground_seen_to_m", p.ground_seen_to_m);
    s.Add("ground_profile_segments", static_cast<std::uint64_t>(p.profile_segments));
    s.Add("floor_noise_px", p.floor_noise_px);
    s.Add("depth_folded_pixels", p.folded_pixels);
  }
  // The XH stage's row kernels, as the CPU and its measurement chose them.
  s.Add("xh_kernels", xh::KernelsName(processor_.pipeline().kernels()));
  s.Add("stale_tilt_frames", processor_.stale_tilt_frames());
  std::uint64_t bad_total = 0;
  for (int k = 1; k < static_cast<int>(BadSample::kCount); ++k) {
    const auto kind = static_cast<BadSample>(k);
    if (bad_disparity_[k]) s.Add(std::string("bad_disparity_") + ToString(kind), bad_disparity_[k]);
    if (bad_imu_[k]) s.Add(std::string("bad_imu_") + ToString(kind), bad_imu_[k]);
    bad_total += bad_disparity_[k] + bad_imu_[k];
  }
  s.Add("bad_samples", bad_total);
  // Of both topics, by kind; always present so a monitor can watch them.
  for (const BadSample kind :
       {BadSample::kMalformed, BadSample::kOversized, BadSample::kFutureStamp}) {
    const int k = static_cast<int>(kind);
    s.Add(std::string("bad_samples.") + ToString(kind), bad_disparity_[k] + bad_imu_[k]);
  }
  s.Add("pipeline_errors", processor_.refused_frames());
  s.Add("tracker_refused_frames", processor_.tracker_refused_frames());
  s.Add("tracker_resets", processor_.tracker_resets());
  // Track quality: confirmed and coasting (occluded or merged) tracks of the
  // last frame, births and deaths since the last report, per minute.
  int confirmed = 0;
  int coasting = 0;
  for (const auto& track : processor_.tracks()) {
    confirmed += track.confirmed ? 1 : 0;
    coasting += track.coasting ? 1 : 0;
  }
  s.Add("tracks_confirmed", static_cast<std::uint64_t>(confirmed));
  s.Add("tracks_coasting", static_cast<std::uint64_t>(coasting));
  const double per_minute = dt > 0 ? 60.0 / dt : 0.0;
  s.Add("track_births_per_min", (processor_.track_births() - births_at_report_) * per_minute);
  s.Add("track_deaths_per_min", (processor_.track_deaths() - deaths_at_report_) * per_minute);
  s.Add("reader_resets", reader_resets_);
  s.Add("resident_mb", service::ResidentMegabytes());
  s.Add("samples_lost", participant_.events().samples_lost.load());
  s.Add("samples_rejected", participant_.events().samples_rejected.load());
  s.Add("incompatible_qos", participant_.events().incompatible_qos.load());
  if (!tilt.live) s.Raise(service::Level::kWarn, "tilt stale or missing: calibrated tilt");
  if (bad_total > 0) s.Raise(service::Level::kWarn, "bad samples dropped");
  if (frames == frames_at_report_) s.Raise(service::Level::kError, "no frames");
  diagnostics_.Publish(s, now);
  reported_tilt_live_ = tilt.live;
  frames_at_report_ = frames;
  births_at_report_ = processor_.track_births();
  deaths_at_report_ = processor_.track_deaths();
  latency_sum_s_ = processing_sum_s_ = 0.0;
  latency_count_ = 0;
  last_report_ = now;
}

}  // namespace xhmap::obstacle
