#include "services/obstacle/xh/reference_xh_stage.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace xhmap::xh {

void ReferenceXhStage::Run(const cv::Mat& disparity, const XhStageParams& params, XhMap& map,
                           XhStageStats& stats) {
  if (disparity.type() != CV_32FC1 && disparity.type() != CV_8UC1) {
    throw std::invalid_argument("ReferenceXhStage: disparity must be CV_32FC1 or CV_8UC1");
  }
  if (params.rotate) {
    CompensateRoll(disparity, params.rotation, compensated_);
  } else {
    disparity.copyTo(compensated_);
  }
  if (params.floor_enabled) {
    RemoveFloor(compensated_, params.floor, no_floor_, &floor_mask_, params.floor_rows);
  } else {
    compensated_.copyTo(no_floor_);
    floor_mask_.create(compensated_.size(), CV_8UC1);
    floor_mask_.setTo(0);
  }
  const int first_row = std::clamp(params.first_row, 0, disparity.rows);
  ApplyHeightBand(no_floor_, first_row, params.metric, kept_, &band_mask_);
  map.Reset(params.layout);
  AccumulateXhMap(kept_, first_row, map);
  if (params.floor_enabled)
    AccumulateFloorEvidence(floor_mask_, params.floor, first_row, map, params.floor_rows);

  stats = XhStageStats{};
  stats.first_row = first_row;
  cv::Mat as_float;
  compensated_.convertTo(as_float, CV_32F);
  for (int v = first_row; v < as_float.rows; ++v) {
    const float* d = as_float.ptr<float>(v);
    const std::uint8_t* floor = floor_mask_.ptr<std::uint8_t>(v);
    const std::uint8_t* band = band_mask_.ptr<std::uint8_t>(v);
    for (int u = 0; u < as_float.cols; ++u) {
      if (!(d[u] > 0.0f && d[u] <= std::numeric_limits<float>::max())) continue;
      ++stats.valid_pixels;
      if (floor[u]) {
        ++stats.floor_pixels;
      } else if (params.layout.BinOf(d[u]) < 0) {
        ++stats.out_of_range_pixels;
      } else if (band[u]) {
        ++stats.band_pixels;
      } else {
        ++stats.accepted_pixels;
      }
    }
  }
}

}  // namespace xhmap::xh
