#include "services/obstacle/obstacle_options.h"

#include "services/common/config/frame_id_option.h"
#include "services/obstacle/tracking/tracker_options.h"
#include "services/obstacle/xh/xh_options.h"

namespace xhmap::obstacle {

std::string DirectoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

namespace {

std::string Resolve(const std::string& dir, const std::string& path) {
  if (path.empty() || path.front() == '/') return path;
  return dir + "/" + path;
}

}  // namespace

ObstacleServiceOptions CreateObstacleServiceOptions(const config::Dictionary& d,
                                                    const std::string& config_dir) {
  ObstacleServiceOptions o;
  // Nav2 requires a frame; the camera's tf tree hangs below it.
  o.frame_id = config::GetFrameId(d, "frame_id", o.frame_id);
  o.cx_px = d.GetDouble("cx_px", o.cx_px, {-1.0, 1e5});
  o.cy_px = d.GetDouble("cy_px", o.cy_px, {-1.0, 1e5});
  o.tilt_timeout_s = d.GetDouble("tilt_timeout_s", o.tilt_timeout_s, {0.001, 60.0});
  o.tilt_latency_s = d.GetDouble("tilt_latency_s", o.tilt_latency_s, {0.0, 1.0});
  o.publish_xhmap = d.GetBool("publish_xhmap", o.publish_xhmap);
  o.publish_tracks = d.GetBool("publish_tracks", o.publish_tracks);
  o.publish_disc_map = d.GetBool("publish_disc_map", o.publish_disc_map);
  if (const auto m = d.GetOptionalDictionary("disc_map")) {
    pictures::DiscMapOptions& disc = o.disc_map;
    disc.scale_px_per_count =
        m->GetDouble("scale_px_per_count", disc.scale_px_per_count, {1e-6, 1e4});
    disc.max_diameter_px = m->GetDouble("max_diameter_px", disc.max_diameter_px, {1.0, 4096.0});
    disc.resolution_m = m->GetDouble("resolution_m", disc.resolution_m, {1e-3, 10.0});
    disc.width_m = m->GetDouble("width_m", disc.width_m, {1e-3, 1e4});
    disc.depth_m = m->GetDouble("depth_m", disc.depth_m, {1e-3, 1e4});
    constexpr double kMaxSidePx = 4096.0;
    if (disc.width_m / disc.resolution_m > kMaxSidePx) {
      throw m->Error("width_m", "at most 4096 pixels of resolution_m");
    }
    if (disc.depth_m / disc.resolution_m > kMaxSidePx) {
      throw m->Error("depth_m", "at most 4096 pixels of resolution_m");
    }
  }
  o.pipeline_file = Resolve(config_dir, d.GetString("pipeline_file"));
  o.pipeline = xh::LoadPipelineOptions(o.pipeline_file);
  if (const auto t = d.GetOptionalDictionary("tracking")) {
    o.tracking = tracking::CreateTrackerOptions(*t);
  }
  if (const auto c = d.GetOptionalDictionary("calibration")) {
    o.calibration.frames = c->GetInt("frames", o.calibration.frames, {1, 10000});
    o.calibration.output_path = Resolve(config_dir, c->GetString("output", ""));
    o.calibration.fit.min_disparity_px =
        c->GetDouble("min_disparity_px", o.calibration.fit.min_disparity_px, {0.1, 1000.0});
    o.calibration.fit.max_disparity_px =
        c->GetDouble("max_disparity_px", o.calibration.fit.max_disparity_px, {0.1, 1000.0});
    if (o.calibration.fit.max_disparity_px <= o.calibration.fit.min_disparity_px) {
      throw c->Error("max_disparity_px", "must be above min_disparity_px");
    }
  }
  if (const auto l = d.GetOptionalDictionary("limits")) {
    o.limits.frame.max_width_px = static_cast<unsigned>(
        l->GetInt("max_frame_width_px", static_cast<int>(o.limits.frame.max_width_px), {1, 16384}));
    o.limits.frame.max_height_px = static_cast<unsigned>(l->GetInt(
        "max_frame_height_px", static_cast<int>(o.limits.frame.max_height_px), {1, 16384}));
    o.limits.max_queued_frames =
        l->GetInt("max_queued_frames", o.limits.max_queued_frames, {1, 100});
    o.limits.max_queued_imu_samples =
        l->GetInt("max_queued_imu_samples", o.limits.max_queued_imu_samples, {1, 1000});
    o.limits.max_writers = l->GetInt("max_writers", o.limits.max_writers, {1, 1000});
    o.limits.max_stamp_ahead_s =
        l->GetDouble("max_stamp_ahead_s", o.limits.max_stamp_ahead_s, {0.0, 1e6});
    o.limits.max_resident_mb =
        l->GetDouble("max_resident_mb", o.limits.max_resident_mb, {32.0, 1e6});
  }
  return o;
}

}  // namespace xhmap::obstacle
