#ifndef XHMAP_EVALUATION_GRID_SCORE_H_
#define XHMAP_EVALUATION_GRID_SCORE_H_

#include <vector>

#include "services/common/grid/occupancy_grid.h"
#include "services/obstacle/evaluation/road_plane.h"
#include "services/obstacle/xh/ground_projection.h"

namespace xhmap::evaluation {

// Obstacle cells of the reference: how many points of the reference stand
// between the height limits above the road plane in each cell of a grid.
struct ReferenceOptions {
  int min_points = 3;         // a cell with at least this many is an obstacle
  double min_height_m = 0.3;  // [m] above the road plane
  double max_height_m = 2.0;  // [m]
};

struct ReferenceCells {
  grid::GridLayout layout;
  std::vector<int> points;     // [row * width + col] points within the height limits
  std::vector<char> obstacle;  // points >= min_points
};

// Places each point where the pipeline places evidence of its column and
// depth ('projection'), so that the reference shares the grid's cells.
// Throws std::invalid_argument for min_points < 1 or max <= min height.
ReferenceCells MakeReferenceCells(const std::vector<ScenePoint>& points, const Plane& road,
                                  const xh::GroundProjection& projection,
                                  const grid::GridLayout& layout, const ReferenceOptions& options);

// Counts of one range bin: cells whose centre's x lies in [min_x_m, max_x_m).
struct RangeScore {
  double min_x_m = 0.0;
  double max_x_m = 0.0;
  int occupied = 0;   // grid cells shown occupied (grid::IsShownOccupied)
  int supported = 0;  // of which the reference has an obstacle cell within the tolerance
  int reference = 0;  // reference obstacle cells
  int recalled = 0;   // of which the grid has an occupied cell within the tolerance
  // Share of occupied cells the reference supports (1 when none is occupied).
  double Precision() const {
    return occupied == 0 ? 1.0 : static_cast<double>(supported) / occupied;
  }
  // Share of reference cells marked occupied (1 when there are none).
  double Recall() const { return reference == 0 ? 1.0 : static_cast<double>(recalled) / reference; }
};

// Scores 'grid' against 'reference' (same layout) in consecutive range bins
// [edges[i], edges[i+1]). A cell matches a cell of the other within
// 'tolerance_cells' (Chebyshev distance; 0 = the same cell). Throws
// std::invalid_argument for different layouts, fewer than two edges or
// edges not increasing.
std::vector<RangeScore> ScoreGrid(const grid::OccupancyGrid& grid, const ReferenceCells& reference,
                                  const std::vector<double>& edges_m, int tolerance_cells);

// Bins summed: the counts of [first edge, last edge).
RangeScore Total(const std::vector<RangeScore>& bins);

}  // namespace xhmap::evaluation

#endif  // XHMAP_EVALUATION_GRID_SCORE_H_
