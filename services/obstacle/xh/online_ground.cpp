#include "services/obstacle/xh/online_ground.h"

#include <stdexcept>

namespace xhmap::xh {

void ValidateOnlineGroundOptions(const OnlineGroundOptions& o) {
  ValidateLevelFitOptions(o, "online ground", 256);
  if (o.column_step < 1) {
    throw std::invalid_argument("online ground: column_step must be at least 1");
  }
  if (!(o.spread_rows >= 0.0)) {
    throw std::invalid_argument("online ground: spread_rows must be >= 0");
  }
}

OnlineGroundEstimator::OnlineGroundEstimator(const OnlineGroundOptions& options)
    : options_(options) {
  ValidateOnlineGroundOptions(options_);
}

bool OnlineGroundEstimator::Estimate(const cv::Mat& disparity, FloorBand& band) {
  const OnlineGroundOptions& o = options_;
  if (vdisparity_.rows() != disparity.rows) {
    vdisparity_ =
        VDisparity(o.min_disparity_px, o.max_disparity_px, o.level_width_px, 1, disparity.rows);
    points_.reserve(static_cast<std::size_t>(vdisparity_.levels()));
  } else {
    vdisparity_.Clear();
  }
  vdisparity_.Add(disparity, o.column_step);
  vdisparity_.Peaks(o.min_level_pixels, points_);
  if (static_cast<int>(points_.size()) < o.min_inlier_levels) return false;
  const LineFit fit = FitFloorLine(points_, o);
  if (!fit.ok || fit.inliers < o.min_inlier_levels ||
      fit.inliers < o.min_inlier_fraction * static_cast<double>(points_.size())) {
    return false;
  }
  band.reference_disparity_px = fit.reference_disparity_px;
  band.base_row_px = fit.base_row_px;
  band.increment_rows_per_px = fit.increment_rows_per_px;
  band.spread_rows = o.spread_rows;
  return true;
}

}  // namespace xhmap::xh
