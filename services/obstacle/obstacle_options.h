#ifndef XHMAP_OBSTACLE_OBSTACLE_OPTIONS_H_
#define XHMAP_OBSTACLE_OBSTACLE_OPTIONS_H_

#include <string>

#include "services/common/config/dictionary.h"
#include "services/common/geometry/frames.h"
#include "services/common/pictures/disc_map.h"
#include "services/obstacle/input_limits.h"
#include "services/obstacle/tracking/tracker.h"
#include "services/obstacle/xh/floor_calibration.h"
#include "services/obstacle/xh/pipeline.h"

namespace xhmap::obstacle {

struct CalibrationRunOptions {
  int frames = 30;             // empty-floor frames collected by --calibrate
  std::string output_path;     // where the calibration YAML is written
  xh::CalibrationOptions fit;  // the fit (see floor_calibration.h)
};

// The 'obstacle:' section of config/obstacle.yaml, with the pipeline and
// tracker options it points to.
struct ObstacleServiceOptions {
  // Frame of the grid and the tracks: the base of the camera's tf tree.
  std::string frame_id = geometry::kBaseFrame;
  // Principal point [px]; DisparityImage does not carry it. Negative: the
  // image centre.
  double cx_px = -1.0;
  double cy_px = -1.0;
  // [s] an IMU sample older than this (relative to the frame) is stale: the
  // pipeline then runs on the calibrated tilt and diagnostics say so.
  double tilt_timeout_s = 0.5;
  // [s] how late the IMU's angles are on their stamps (a lagging tilt
  // filter). A sample with a roll rate is carried to the frame time and
  // this much further; without a rate it does nothing.
  double tilt_latency_s = 0.0;
  bool publish_xhmap = true;
  bool publish_tracks = true;
  // The paper's grey-level obstacle map as a mono8 image (see disc_map.h).
  bool publish_disc_map = false;
  pictures::DiscMapOptions disc_map;
  std::string pipeline_file;  // resolved against the configuration's folder
  xh::PipelineOptions pipeline;
  tracking::TrackerOptions tracking;
  CalibrationRunOptions calibration;
  InputLimits limits;
};

// Reads the obstacle section; 'config_dir' resolves relative paths. Loads
// the pipeline file (which loads the floor calibration it names).
ObstacleServiceOptions CreateObstacleServiceOptions(const config::Dictionary& d,
                                                    const std::string& config_dir);

// Folder of a path ("." when it has none).
std::string DirectoryOf(const std::string& path);

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_OBSTACLE_OPTIONS_H_
