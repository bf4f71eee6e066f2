#ifndef XHMAP_XH_ONLINE_GROUND_H_
#define XHMAP_XH_ONLINE_GROUND_H_

#include <vector>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/floor_line_fit.h"
#include "services/obstacle/xh/floor_removal.h"
#include "services/obstacle/xh/v_disparity.h"

namespace xhmap::xh {

// Per-frame v-disparity line fit, for a robot whose floor band cannot be
// calibrated. Fixed spread; buffers are kept, so after the first frame of a
// size Estimate does not allocate.
struct OnlineGroundOptions {
  double min_disparity_px = 4.0;  // [px] levels used for the fit
  double max_disparity_px = 48.0;
  double level_width_px = 1.0;
  int column_step = 2;        // every n-th column is sampled
  int min_level_pixels = 20;  // sampled pixels per level
  double inlier_threshold_rows = 3.0;
  double min_increment_rows_per_px = 0.1;
  double max_increment_rows_per_px = 200.0;
  int min_inlier_levels = 5;
  double min_inlier_fraction = 0.5;
  double spread_rows = 6.0;  // [rows] of the estimated band
};

void ValidateOnlineGroundOptions(const OnlineGroundOptions& options);

class OnlineGroundEstimator {
 public:
  explicit OnlineGroundEstimator(const OnlineGroundOptions& options);

  // Fits the floor line of this frame; false (band untouched) when the
  // frame shows no floor line.
  bool Estimate(const cv::Mat& disparity, FloorBand& band);

 private:
  OnlineGroundOptions options_;
  VDisparity vdisparity_;
  std::vector<LevelPoint> points_;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_ONLINE_GROUND_H_
