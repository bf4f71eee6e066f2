#include "services/obstacle/evaluation/grid_score.h"

#include <algorithm>
#include <stdexcept>

#include "services/common/grid/cell_values.h"

namespace xhmap::evaluation {
namespace {

bool SameLayout(const grid::GridLayout& a, const grid::GridLayout& b) {
  return a.width == b.width && a.height == b.height && a.resolution_m == b.resolution_m &&
         a.origin_x_m == b.origin_x_m && a.origin_y_m == b.origin_y_m;
}

// True when 'set' holds a cell within 'tolerance' of (col, row).
template <typename Pred>
bool AnyNear(const grid::GridLayout& layout, int col, int row, int tolerance, Pred set) {
  for (int r = std::max(0, row - tolerance); r <= std::min(layout.height - 1, row + tolerance);
       ++r) {
    for (int c = std::max(0, col - tolerance); c <= std::min(layout.width - 1, col + tolerance);
         ++c) {
      if (set(layout.Index(c, r))) return true;
    }
  }
  return false;
}

}  // namespace

ReferenceCells MakeReferenceCells(const std::vector<ScenePoint>& points, const Plane& road,
                                  const xh::GroundProjection& projection,
                                  const grid::GridLayout& layout, const ReferenceOptions& options) {
  if (options.min_points < 1 || !(options.max_height_m > options.min_height_m)) {
    throw std::invalid_argument(
        "reference: min_points must be >= 1 and max_height_m above min_height_m");
  }
  ReferenceCells out;
  out.layout = layout;
  const std::size_t size =
      static_cast<std::size_t>(layout.width) * static_cast<std::size_t>(layout.height);
  out.points.assign(size, 0);
  out.obstacle.assign(size, 0);
  for (const ScenePoint& p : points) {
    const double h = road.HeightOf(p.position_m);
    if (h < options.min_height_m || h > options.max_height_m) continue;
    double x = 0.0, y = 0.0;
    projection.ToBase(p.u_px, p.position_m.z(), x, y);
    int col = 0, row = 0;
    if (layout.CellOf(x, y, col, row)) ++out.points[layout.Index(col, row)];
  }
  for (std::size_t i = 0; i < size; ++i) out.obstacle[i] = out.points[i] >= options.min_points;
  return out;
}

std::vector<RangeScore> ScoreGrid(const grid::OccupancyGrid& grid, const ReferenceCells& reference,
                                  const std::vector<double>& edges_m, int tolerance_cells) {
  if (!SameLayout(grid, reference.layout) || grid.data.size() != reference.obstacle.size()) {
    throw std::invalid_argument("ScoreGrid: the grid and the reference differ in layout");
  }
  if (edges_m.size() < 2 || !std::is_sorted(edges_m.begin(), edges_m.end()) ||
      std::adjacent_find(edges_m.begin(), edges_m.end()) != edges_m.end() || tolerance_cells < 0) {
    throw std::invalid_argument(
        "ScoreGrid: give two or more increasing range edges and a tolerance >= 0");
  }
  std::vector<RangeScore> bins(edges_m.size() - 1);
  for (std::size_t b = 0; b < bins.size(); ++b) {
    bins[b].min_x_m = edges_m[b];
    bins[b].max_x_m = edges_m[b + 1];
  }
  const auto occupied = [&](std::size_t i) { return grid::IsShownOccupied(grid.data[i]); };
  const auto obstacle = [&](std::size_t i) { return reference.obstacle[i] != 0; };
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) {
      double x = 0.0, y = 0.0;
      grid.CellCentre(col, row, x, y);
      if (x < edges_m.front() || x >= edges_m.back()) continue;
      RangeScore& s =
          bins[static_cast<std::size_t>(std::upper_bound(edges_m.begin(), edges_m.end(), x) -
                                        edges_m.begin()) -
               1];
      const std::size_t i = grid.Index(col, row);
      if (occupied(i)) {
        ++s.occupied;
        s.supported += AnyNear(grid, col, row, tolerance_cells, obstacle);
      }
      if (obstacle(i)) {
        ++s.reference;
        s.recalled += AnyNear(grid, col, row, tolerance_cells, occupied);
      }
    }
  }
  return bins;
}

RangeScore Total(const std::vector<RangeScore>& bins) {
  RangeScore t;
  if (bins.empty()) return t;
  t.min_x_m = bins.front().min_x_m;
  t.max_x_m = bins.back().max_x_m;
  for (const RangeScore& b : bins) {
    t.occupied += b.occupied;
    t.supported += b.supported;
    t.reference += b.reference;
    t.recalled += b.recalled;
  }
  return t;
}

}  // namespace xhmap::evaluation
