#include "services/obstacle/xh/floor_removal.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace xhmap::xh {
namespace {

template <typename T>
void RemoveRows(const cv::Mat& src, const FloorBand& band, const FloorRows* rows, cv::Mat& dst,
                cv::Mat* removed) {
  for (int v = 0; v < src.rows; ++v) {
    const T* in = src.ptr<T>(v);
    T* out = dst.ptr<T>(v);
    std::uint8_t* mask = removed ? removed->ptr<std::uint8_t>(v) : nullptr;
    const DisparityInterval floor = FloorIntervalOfRow(band, rows, v);
    for (int u = 0; u < src.cols; ++u) {
      const float d = static_cast<float>(in[u]);
      const bool is_floor = d > 0.0f && floor.Contains(d);
      out[u] = is_floor ? T(0) : in[u];
      if (mask) mask[u] = is_floor ? 255 : 0;
    }
  }
}

}  // namespace

void ValidateFloorBand(const FloorBand& b) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("floor band: " + what);
  };
  require(std::isfinite(b.reference_disparity_px), "reference_disparity_px must be finite");
  require(std::isfinite(b.base_row_px), "base_row_px must be finite");
  require(std::isfinite(b.increment_rows_per_px) && b.increment_rows_per_px > 0.0,
          "increment_rows_per_px must be > 0");
  require(std::isfinite(b.spread_rows) && b.spread_rows >= 0.0, "spread_rows must be >= 0");
}

DisparityInterval FloorDisparityInterval(const FloorBand& b, double v) {
  const double inv = 1.0 / b.increment_rows_per_px;
  return {b.reference_disparity_px + (v - b.base_row_px - b.spread_rows) * inv,
          b.reference_disparity_px + (v - b.base_row_px + b.spread_rows) * inv};
}

bool IsFloorPixel(const FloorBand& band, int v, float disparity_px) {
  // The comparison also refuses NaN; +Inf is above every finite interval.
  return disparity_px > 0.0f && FloorDisparityInterval(band, v).Contains(disparity_px);
}

FloorBand FloorBandAtPitch(const FloorBand& c, double calibration_pitch_rad, double pitch_rad,
                           double focal_px) {
  // Calibration fixes h / B = increment cos(theta_c) and the row of the
  // horizon at zero pitch (the principal row, in theory).
  const double height_over_baseline = c.increment_rows_per_px * std::cos(calibration_pitch_rad);
  const double zero_pitch_row = c.base_row_px - c.increment_rows_per_px * c.reference_disparity_px +
                                focal_px * std::tan(calibration_pitch_rad);
  FloorBand b = c;
  b.increment_rows_per_px = height_over_baseline / std::cos(pitch_rad);
  b.base_row_px = zero_pitch_row - focal_px * std::tan(pitch_rad) +
                  b.increment_rows_per_px * b.reference_disparity_px;
  return b;
}

void RemoveFloor(const cv::Mat& src, const FloorBand& band, cv::Mat& dst, cv::Mat* removed,
                 const FloorRows* rows) {
  if (src.type() != CV_32FC1 && src.type() != CV_8UC1) {
    throw std::invalid_argument("RemoveFloor: disparity must be CV_32FC1 or CV_8UC1");
  }
  CheckFloorRows(rows, src.rows);
  dst.create(src.size(), src.type());
  if (removed) removed->create(src.size(), CV_8UC1);
  if (src.type() == CV_32FC1) {
    RemoveRows<float>(src, band, rows, dst, removed);
  } else {
    RemoveRows<std::uint8_t>(src, band, rows, dst, removed);
  }
}

void AccumulateFloorEvidence(const cv::Mat& removed, const FloorBand& band, int first_row,
                             XhMap& map, const FloorRows* rows) {
  CheckFloorRows(rows, removed.rows);
  const XhMapLayout& l = map.layout;
  for (int v = first_row; v < removed.rows; ++v) {
    const int bin = l.BinOf(static_cast<float>(FloorLineOfRow(band, rows, v)));
    if (bin < 0) continue;
    const std::uint8_t* mask = removed.ptr<std::uint8_t>(v);
    for (int u = 0; u < removed.cols; ++u) {
      if (mask[u]) ++map.floor_counts[l.Index(l.BandOf(u), bin)];
    }
  }
}

void CheckFloorRows(const FloorRows* rows, int frame_rows) {
  if (rows && (rows->rows() != frame_rows ||
               static_cast<int>(rows->line_disparity_px.size()) != frame_rows)) {
    throw std::invalid_argument("floor rows: " + std::to_string(rows->rows()) +
                                " rows given for a frame of " + std::to_string(frame_rows));
  }
}

}  // namespace xhmap::xh
