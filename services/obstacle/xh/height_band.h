#ifndef XHMAP_XH_HEIGHT_BAND_H_
#define XHMAP_XH_HEIGHT_BAND_H_

#include <opencv2/core.hpp>

#include "services/obstacle/xh/xh_types.h"

namespace xhmap::xh {

// Which points can be obstacles: the paper drops the top third of the image
// (RemoveTopThird); the metric band keeps points whose height above the
// floor lies in [min_height_m, max_height_m].
struct HeightBandOptions {
  double top_fraction = 1.0 / 3.0;  // rows [0, round(top_fraction * rows)) are skipped
  bool metric_enabled = true;
  double min_height_m = 0.10;  // [m]
  double max_height_m = 2.00;  // [m]
};

// Throws std::invalid_argument naming the first unusable value.
void ValidateHeightBandOptions(const HeightBandOptions& options);

// First row that is used (rows above it are skipped, not read).
int FirstUsedRow(double top_fraction, int rows);

// Height above a flat floor [m] of the point seen at row v with disparity d
// (> 0) by a camera at height h and pitch theta (nose down):
//   h - (B / d) ((v - cy) cos(theta) + f sin(theta)).
double HeightAboveFloor(const geometry::StereoIntrinsics& geometry, double camera_height_m,
                        double pitch_rad, double v, double disparity_px);

// The metric band of one frame. With s(v) = B ((v - cy) cos(theta) + f sin(theta))
// a point is kept when h - max <= s(v) / d <= h - min.
struct MetricBand {
  bool enabled = false;
  double s0 = 0.0;  // s(v) = s0 + s1 v [m px]
  double s1 = 0.0;
  double a = 0.0;  // h - max_height [m]
  double b = 0.0;  // h - min_height [m]
};

MetricBand MakeMetricBand(const HeightBandOptions& options,
                          const geometry::StereoIntrinsics& geometry, double camera_height_m,
                          double pitch_rad);

// Disparities of row v whose points lie inside the band (All() when the
// band is disabled). Every implementation classifies with this interval.
DisparityInterval MetricBandInterval(const MetricBand& band, double v);

// Reference implementation: dst = src with rows above 'first_row' and valid
// pixels outside the metric band set to 0; 'removed' (optional, CV_8UC1)
// marks the latter with 255. src is CV_32FC1 or CV_8UC1.
void ApplyHeightBand(const cv::Mat& src, int first_row, const MetricBand& band, cv::Mat& dst,
                     cv::Mat* removed = nullptr);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_HEIGHT_BAND_H_
