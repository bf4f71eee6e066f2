#ifndef XHMAP_XH_FLOOR_REMOVAL_H_
#define XHMAP_XH_FLOOR_REMOVAL_H_

#include <vector>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/xh_map.h"
#include "services/obstacle/xh/xh_types.h"

namespace xhmap::xh {

// The calibrated floor band (paper section 4.2, RemoveFloorBkGnd). On a flat
// floor the floor row at disparity d is linear in d:
//   v_floor(d) = base + increment * (d - reference)
// and a pixel (v, d) is floor when |v - v_floor(d)| <= spread.
// For a camera at height h, baseline B and pitch theta (nose down) the exact
// line is v_floor(d) = cy - f tan(theta) + d h / (B cos(theta)).
struct FloorBand {
  double reference_disparity_px = 0.0;  // [px] d at which v_floor = base
  double base_row_px = 0.0;             // [rows]
  double increment_rows_per_px = 5.0;   // [rows/px], > 0: nearer floor is lower
  double spread_rows = 4.0;             // [rows] half-width of the removed band
};

// Throws std::invalid_argument naming the first unusable value.
void ValidateFloorBand(const FloorBand& band);

inline double FloorRow(const FloorBand& b, double disparity_px) {
  return b.base_row_px + b.increment_rows_per_px * (disparity_px - b.reference_disparity_px);
}

// Disparity of the floor line at row v [px] (may be <= 0 above the horizon).
inline double FloorDisparityAtRow(const FloorBand& b, double v) {
  return b.reference_disparity_px + (v - b.base_row_px) / b.increment_rows_per_px;
}

// The disparities that are floor in row v: those with |v - v_floor(d)| <=
// spread. Every implementation classifies with this interval.
DisparityInterval FloorDisparityInterval(const FloorBand& band, double v);

// True for a valid disparity (finite, > 0) that is floor at row v.
bool IsFloorPixel(const FloorBand& band, int v, float disparity_px);

// The floor given row by row, as the ground profile (ground_profile.h)
// gives it for a floor that is not flat: row v's floor disparities are
// interval[v] (empty where the row shows no floor) and its floor line's
// disparity is line_disparity_px[v] (NaN there). Both hold one entry per
// row of the compensated frame.
struct FloorRows {
  std::vector<DisparityInterval> interval;
  std::vector<double> line_disparity_px;

  int rows() const { return static_cast<int>(interval.size()); }
};

// Row v's floor disparities and floor line: from 'rows' when given (v must
// be one of its rows), else from the band.
inline DisparityInterval FloorIntervalOfRow(const FloorBand& band, const FloorRows* rows, int v) {
  return rows ? rows->interval[v] : FloorDisparityInterval(band, v);
}
inline double FloorLineOfRow(const FloorBand& band, const FloorRows* rows, int v) {
  return rows ? rows->line_disparity_px[v] : FloorDisparityAtRow(band, v);
}

// The line of a flat floor seen at 'pitch' when 'calibrated' was measured
// at 'calibration_pitch' with the same camera. From the exact line: the
// horizon row cy - f tan(theta) moves by -f (tan(pitch) - tan(calibration
// pitch)) (about -f tan(delta) rows: nose down moves the floor up the image)
// and the increment scales by cos(calibration pitch) / cos(pitch).
FloorBand FloorBandAtPitch(const FloorBand& calibrated, double calibration_pitch_rad,
                           double pitch_rad, double focal_px);

// Reference implementation: dst = src with floor pixels set to 0; when
// 'removed' is given it becomes a CV_8UC1 mask (255 = removed). src is
// CV_32FC1 or CV_8UC1. With 'rows' (one entry per row of src) the floor is
// taken row by row from it instead of the band.
void RemoveFloor(const cv::Mat& src, const FloorBand& band, cv::Mat& dst,
                 cv::Mat* removed = nullptr, const FloorRows* rows = nullptr);

// Reference floor evidence: each pixel of 'removed' (CV_8UC1, nonzero = floor)
// in rows [first_row, rows) counts in map.floor_counts at its column's band
// and the bin of the floor line at its row (rows whose floor line is outside
// the range count nowhere).
void AccumulateFloorEvidence(const cv::Mat& removed, const FloorBand& band, int first_row,
                             XhMap& map, const FloorRows* rows = nullptr);

// Throws std::invalid_argument unless 'rows' (when given) has 'frame_rows'
// entries in both vectors.
void CheckFloorRows(const FloorRows* rows, int frame_rows);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_FLOOR_REMOVAL_H_
