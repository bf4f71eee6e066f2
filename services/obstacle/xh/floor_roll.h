#ifndef XHMAP_XH_FLOOR_ROLL_H_
#define XHMAP_XH_FLOOR_ROLL_H_

#include <vector>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/floor_removal.h"
#include "services/obstacle/xh/roll_compensation.h"
#include "services/obstacle/xh/xh_types.h"

namespace xhmap::xh {

// The residual roll of a frame measured on its floor: what the roll
// compensation about to be applied still leaves.
struct FloorRollOptions {
  bool enabled = true;
  int column_step = 16;  // [px] sample every column_step-th column ...
  int row_step = 8;      // [px] ... of every row_step-th row
  // [rows] a sample is a floor candidate when its row is at most this far
  // from the floor line at its disparity. A residual e moves the floor at
  // the image edge by about (width / 2) tan(e) rows: 40 rows catches 7 deg
  // on a 640 px frame.
  double window_rows = 40.0;
  int min_inliers = 150;             // fewer floor samples: no estimate
  double max_rms_rows = 4.0;         // [rows] a fit spread wider than this: no estimate
  double max_residual_rad = 0.1745;  // [rad] larger residuals (10 deg) are refused
};

// Throws std::invalid_argument naming the first unusable value.
void ValidateFloorRollOptions(const FloorRollOptions& options);

// What one frame's floor says about the roll.
struct FloorRollEstimate {
  bool ok = false;
  // [rad] to add to the applied rotation angle (and so to the measured
  // roll) for the floor to be level in the compensated frame.
  double residual_rad = 0.0;
  int candidates = 0;     // samples in the window
  int inliers = 0;        // samples the final fit kept
  double rms_rows = 0.0;  // [rows] of the inliers around the fitted plane
};

// Fits the floor plane d = a u' + b v' + c to samples of the compensated
// frame (u', v'). In the frame rotated by a residual e from level, the
// level row is cy + sin e (u' - cx) + cos e (v' - cy) and the floor's
// disparity depends on that row alone, so a / b = tan e.
// The fit is iteratively reweighted least squares (Tukey weights in rows,
// scale from the median residual) seeded with the band itself: the same
// frame gives the same estimate. Buffers are kept: after the first frame of
// a size Estimate does not allocate.
class FloorRollEstimator {
 public:
  explicit FloorRollEstimator(const FloorRollOptions& options = {});

  // 'disparity' is CV_32FC1 or CV_8UC1 (0, negative, NaN and Inf are no
  // match), 'floor' the band at the frame's pitch, 'rotation' the roll
  // compensation the frame will get (identity when none), 'first_row' the
  // first row of the compensated frame the pipeline uses.
  FloorRollEstimate Estimate(const cv::Mat& disparity, const FloorBand& floor,
                             const ImageRotation& rotation, int first_row);

  const FloorRollOptions& options() const { return options_; }

 private:
  template <typename T>
  void Collect(const cv::Mat& disparity, const FloorBand& floor, const ImageRotation& rotation,
               int first_row);

  FloorRollOptions options_;
  // The samples, one array per coordinate: u' - cx, v' - cy [px] and the
  // disparity [px], padded for the fit's lanes.
  std::vector<float> xs_;
  std::vector<float> ys_;
  std::vector<float> ds_;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_FLOOR_ROLL_H_
