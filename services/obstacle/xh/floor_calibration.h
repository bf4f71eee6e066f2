#ifndef XHMAP_XH_FLOOR_CALIBRATION_H_
#define XHMAP_XH_FLOOR_CALIBRATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/floor_line_fit.h"
#include "services/obstacle/xh/floor_removal.h"
#include "services/obstacle/xh/v_disparity.h"
#include "services/obstacle/xh/xh_types.h"

namespace xhmap::xh {

// A floor band measured on frames of an empty floor, with the tilt and the
// camera it was measured with and the quality of the fit.
struct FloorCalibration {
  FloorBand band;
  double roll_rad = 0.0;                // [rad] tilt at calibration
  double pitch_rad = 0.0;               // [rad]
  geometry::StereoIntrinsics geometry;  // camera at calibration
  int image_width = 0;
  int image_height = 0;
  // Quality.
  int frames = 0;
  int levels_used = 0;    // disparity levels that gave a floor row
  int inlier_levels = 0;  // of which on the fitted line
  double inlier_fraction = 0.0;
  double rms_residual_rows = 0.0;     // [rows] inlier levels about the line
  double floor_pixel_fraction = 0.0;  // valid pixels within the spread of the line
  // Roll of the camera relative to the floor found in the frames (0 unless
  // estimated); roll_rad is then the tilt reading minus it, so that the
  // pipeline's compensation by (measured - calibrated) levels the floor.
  double estimated_roll_rad = 0.0;
};

struct CalibrationOptions {
  double min_disparity_px = 2.0;       // [px] centre of the first level; also the band's reference
  double max_disparity_px = 64.0;      // [px] centre of the last level
  double level_width_px = 1.0;         // [px]
  int min_level_pixels = 30;           // per frame, for a level to give a floor row
  double inlier_threshold_rows = 3.0;  // [rows] RANSAC consensus distance
  double min_increment_rows_per_px = 0.1;
  double max_increment_rows_per_px = 200.0;
  int min_inlier_levels = 5;
  double min_inlier_fraction = 0.5;
  double min_floor_pixel_fraction = 0.02;
  double spread_quantile = 0.99;    // of floor pixels' |row residual|
  double spread_margin_rows = 1.0;  // [rows] added to the quantile
  double min_spread_rows = 2.0;     // [rows]
  double max_spread_rows = 80.0;    // [rows]
  // Estimate the camera's roll relative to the floor from the frames (for
  // a camera without a tilt sensor, or a rig that is not level): the floor
  // line is fitted in 'roll_strips' column strips, the roll follows from
  // how its row changes across them, and the band is fitted on the frames
  // compensated by it. The frames are kept until Finish.
  bool estimate_roll = false;
  int roll_strips = 6;
};

void ValidateCalibrationOptions(const CalibrationOptions& options);

enum class CalibrationStatus {
  kOk,
  kNoFrames,
  kNoFloor,  // the frames show no floor line
};

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::kNoFrames;
  std::string message;  // why, when not kOk
  FloorCalibration calibration;
  std::vector<LevelPoint> points;  // the level peaks, inliers marked
};

// Accumulates frames of an empty floor and fits the floor band.
class FloorCalibrator {
 public:
  // Throws std::invalid_argument for bad options.
  explicit FloorCalibrator(const CalibrationOptions& options);

  // The first frame fixes the size; later frames must match (throws
  // std::invalid_argument). CV_32FC1 or CV_8UC1.
  void AddFrame(const cv::Mat& disparity);
  int frames() const { return frames_; }

  // Fits the band; 'geometry' and 'tilt' are recorded in the result.
  CalibrationResult Finish(const geometry::StereoIntrinsics& geometry,
                           const geometry::RollPitch& tilt) const;

  // The v-disparity the last Finish fitted (before it: of the frames as
  // given; empty before the first frame).
  const VDisparity& vdisparity() const {
    return options_.estimate_roll && compensated_.rows() > 0 ? compensated_ : vdisparity_;
  }

 private:
  // Fits the band to 'vdisparity' (frames already accumulated).
  CalibrationResult Fit(const VDisparity& vdisparity, const geometry::StereoIntrinsics& geometry,
                        const geometry::RollPitch& tilt) const;
  // Roll of the floor in the kept frames; false when it cannot be found.
  bool EstimateRoll(double& roll_rad, std::string& why) const;

  CalibrationOptions options_;
  VDisparity vdisparity_;
  mutable VDisparity compensated_;  // estimate_roll: the frames after compensation
  std::vector<cv::Mat> kept_frames_;
  int frames_ = 0;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_FLOOR_CALIBRATION_H_
