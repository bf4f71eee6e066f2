#include "services/obstacle/xh/evidence.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace xhmap::xh {

void ValidateEvidenceOptions(const EvidenceOptions& o) {
  if (o.occupied_min_count < 1) {
    throw std::invalid_argument("evidence: occupied_min_count must be at least 1");
  }
  if (!(std::isfinite(o.occupied_min_area_m2) && o.occupied_min_area_m2 >= 0.0)) {
    throw std::invalid_argument("evidence: occupied_min_area_m2 must be >= 0");
  }
  if (!(std::isfinite(o.saturation_area_m2) && o.saturation_area_m2 > o.occupied_min_area_m2)) {
    throw std::invalid_argument("evidence: saturation_area_m2 must be above occupied_min_area_m2");
  }
  if (o.free_min_floor_pixels < 0) {
    throw std::invalid_argument("evidence: free_min_floor_pixels must be >= 0");
  }
}

namespace {

// The one rule of both thresholds, for whole or pooled pixels.
bool PassesThresholds(double count, double area_m2, const EvidenceOptions& o) {
  return count >= o.occupied_min_count && area_m2 >= o.occupied_min_area_m2;
}

}  // namespace

bool IsObstacleCell(std::uint32_t count, double disparity_px, double baseline_m,
                    const EvidenceOptions& o) {
  return disparity_px > 0.0 &&
         PassesThresholds(count, VisibleAreaM2(count, disparity_px, baseline_m), o);
}

std::int8_t OccupancyFromEvidence(std::uint32_t count, double disparity_px, double baseline_m,
                                  const EvidenceOptions& o) {
  if (!(disparity_px > 0.0)) return grid::kOccupancyFree;
  return OccupancyFromArea(count, VisibleAreaM2(count, disparity_px, baseline_m), o);
}

std::int8_t OccupancyFromArea(double count, double area, const EvidenceOptions& o) {
  if (!PassesThresholds(count, area, o)) return grid::kOccupancyFree;
  if (o.cell_values == CellValues::kTrinary) return grid::kOccupancyObstacle;
  const double t = std::clamp(
      (area - o.occupied_min_area_m2) / (o.saturation_area_m2 - o.occupied_min_area_m2), 0.0, 1.0);
  return static_cast<std::int8_t>(std::lround(
      grid::kOccupancyObstacleMin + t * (grid::kOccupancyMax - grid::kOccupancyObstacleMin)));
}

}  // namespace xhmap::xh
