#ifndef XHMAP_XH_OBSTACLE_EXTRACTION_H_
#define XHMAP_XH_OBSTACLE_EXTRACTION_H_

#include <cstdint>
#include <vector>

#include "services/obstacle/xh/evidence.h"
#include "services/obstacle/xh/ground_projection.h"
#include "services/obstacle/xh/xh_map.h"

namespace xhmap::xh {

// Obstacle cells (IsObstacleCell) take part.
struct ExtractionOptions {
  int min_detection_pixels = 60;  // smaller groups of cells are dropped
  bool eight_connected = true;    // diagonal neighbours (band +-1, bin +-1) join
};

void ValidateExtractionOptions(const ExtractionOptions& options);

// One group of connected XH-map cells.
struct Detection {
  double u_px = 0.0;            // [px] centroid column of the group's pixels
  double disparity_px = 0.0;    // [px] centroid disparity
  double depth_m = 0.0;         // [m] Z = f B / d of the centroid (optical axis)
  double lateral_m = 0.0;       // [m] X = (u - cx) Z / f, right of the optical axis
  double x_m = 0.0;             // [m] base_link, forward
  double y_m = 0.0;             // [m] base_link, left
  double width_m = 0.0;         // [m] span of the group's bands at the centroid depth
  double depth_extent_m = 0.0;  // [m] span of its bins' depths (bin edges)
  std::uint32_t pixel_count = 0;
  int cell_count = 0;
  int first_band = 0;
  int last_band = 0;
  int first_bin = 0;  // farthest
  int last_bin = 0;   // nearest
};

// Connected-component labelling of the XH-map. Keeps its buffers: after the
// first call with a layout, Extract does not allocate (the output vector's
// capacity is reserved to the largest possible number of groups).
class ObstacleExtractor {
 public:
  ObstacleExtractor(const ExtractionOptions& options, const EvidenceOptions& evidence);

  // Replaces 'out' by the detections, nearest first.
  void Extract(const XhMap& map, const GroundProjection& projection, std::vector<Detection>& out);

 private:
  ExtractionOptions options_;
  EvidenceOptions evidence_;
  std::vector<std::uint8_t> obstacle_;
  std::vector<int> label_;
  std::vector<int> stack_;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_OBSTACLE_EXTRACTION_H_
