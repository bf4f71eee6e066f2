#ifndef XHMAP_XH_EVIDENCE_H_
#define XHMAP_XH_EVIDENCE_H_

#include <cstdint>

#include "services/common/grid/cell_values.h"

namespace xhmap::xh {

// How an XH-map cell's pixels become obstacle evidence. The paper sizes an
// obstacle by its pixel count q; a pixel at disparity d covers (Z / f)^2 =
// (B / d)^2 square metres, so q (B / d)^2 is the visible area, the same
// for an object near or far. A cell is an obstacle when it has enough
// pixels and they cover enough area; mismatched specks near the camera
// (many pixels, little area) and single pixels far away are not.
// What an obstacle cell holds: kOccupancyObstacle (100) always, which Nav2's
// static layer with default parameters reads as lethal, or a value graded
// from kOccupancyObstacleMin (65) to kOccupancyMax by the visible area.
enum class CellValues { kTrinary, kGraded };

struct EvidenceOptions {
  int occupied_min_count = 25;          // pixels a cell needs to be an obstacle
  double occupied_min_area_m2 = 0.004;  // [m^2] visible area it needs (0: none)
  double saturation_area_m2 = 0.05;     // [m^2] area at which it is certain (100)
  int free_min_floor_pixels = 10;       // floor pixels a cell needs to be called free
  CellValues cell_values = CellValues::kTrinary;
  // Near the camera a grid cell spans many disparity bins (a 0.4 m cell at
  // 5 m holds 12 bins of 0.5 px for KITTI's f B = 380 px m), and a low
  // obstacle that recedes in depth inside a band (a verge, a kerb along the
  // road) leaves each of them below the thresholds. Pooled, the pixels of
  // the XH-map cells that are no obstacle on their own are summed per grid
  // cell (along their band's columns at their centroid depth), and a grid
  // cell whose pooled pixels pass both thresholds is an obstacle.
  bool pool_in_grid_cells = false;
};

// Throws std::invalid_argument naming the first unusable value.
void ValidateEvidenceOptions(const EvidenceOptions& options);

// Visible area [m^2] of 'count' pixels at disparity d [px] (d > 0).
inline double VisibleAreaM2(std::uint32_t count, double disparity_px, double baseline_m) {
  const double size = baseline_m / disparity_px;
  return count * size * size;
}

bool IsObstacleCell(std::uint32_t count, double disparity_px, double baseline_m,
                    const EvidenceOptions& options);

// The same for 'count' pixels (not necessarily whole: pooled shares)
// covering 'area_m2'.
std::int8_t OccupancyFromArea(double count, double area_m2, const EvidenceOptions& options);

// The one table from evidence to grid values: no obstacle is 0; an
// obstacle cell is grid::kOccupancyObstacle (trinary), or (graded) rises
// linearly from grid::kOccupancyObstacleMin at occupied_min_area_m2 to
// grid::kOccupancyMax at saturation_area_m2.
std::int8_t OccupancyFromEvidence(std::uint32_t count, double disparity_px, double baseline_m,
                                  const EvidenceOptions& options);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_EVIDENCE_H_
