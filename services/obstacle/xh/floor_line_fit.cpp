#include "services/obstacle/xh/floor_line_fit.h"

#include <cmath>
#include <limits>

namespace xhmap::xh {
namespace {

constexpr int kMaxRefinements = 8;

struct Line {
  double base = 0.0;
  double increment = 0.0;
  double reference = 0.0;
  double At(double d) const { return base + increment * (d - reference); }
};

// Marks inliers of 'line'; returns their count and residual sum.
int MarkInliers(std::vector<LevelPoint>& points, const Line& line, double threshold,
                double& residual_sum) {
  int n = 0;
  residual_sum = 0.0;
  for (LevelPoint& p : points) {
    const double r = std::abs(p.row_px - line.At(p.disparity_px));
    p.inlier = r <= threshold;
    if (p.inlier) {
      ++n;
      residual_sum += r;
    }
  }
  return n;
}

// The inliers of a candidate line, counted without a branch or a store
// per point (the pair search calls it for every pair of levels); only a
// line that can win needs its residual sum (ResidualSum).
int CountInliers(const std::vector<LevelPoint>& points, const Line& line, double threshold) {
  int n = 0;
  for (const LevelPoint& p : points) n += std::abs(p.row_px - line.At(p.disparity_px)) <= threshold;
  return n;
}

// MarkInliers' residual sum, without marking, in the same order.
double ResidualSum(const std::vector<LevelPoint>& points, const Line& line, double threshold) {
  double sum = 0.0;
  for (const LevelPoint& p : points) {
    const double r = std::abs(p.row_px - line.At(p.disparity_px));
    if (r <= threshold) sum += r;
  }
  return sum;
}

// Least squares v = base + increment (d - reference) over the inliers.
bool RefitInliers(const std::vector<LevelPoint>& points, Line& line) {
  double n = 0.0, sx = 0.0, sy = 0.0;
  for (const LevelPoint& p : points) {
    if (!p.inlier) continue;
    n += 1.0;
    sx += p.disparity_px - line.reference;
    sy += p.row_px;
  }
  if (n < 2.0) return false;
  const double mx = sx / n;
  const double my = sy / n;
  double sxx = 0.0, sxy = 0.0;
  for (const LevelPoint& p : points) {
    if (!p.inlier) continue;
    const double x = p.disparity_px - line.reference - mx;
    sxx += x * x;
    sxy += x * (p.row_px - my);
  }
  if (!(sxx > 1e-12)) return false;
  line.increment = sxy / sxx;
  line.base = my - line.increment * mx;
  return true;
}

}  // namespace

LineFit FitFloorLine(std::vector<LevelPoint>& points, double reference_disparity_px,
                     double threshold_rows, double min_increment, double max_increment) {
  LineFit fit;
  fit.reference_disparity_px = reference_disparity_px;
  const std::size_t n = points.size();
  int best_count = 0;
  double best_residual = std::numeric_limits<double>::infinity();
  Line best;
  best.reference = reference_disparity_px;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dd = points[j].disparity_px - points[i].disparity_px;
      if (std::abs(dd) < 1e-9) continue;
      Line line;
      line.reference = reference_disparity_px;
      line.increment = (points[j].row_px - points[i].row_px) / dd;
      if (!(line.increment >= min_increment && line.increment <= max_increment)) continue;
      line.base =
          points[i].row_px + line.increment * (reference_disparity_px - points[i].disparity_px);
      const int count = CountInliers(points, line, threshold_rows);
      if (count < best_count) continue;
      const double residual = ResidualSum(points, line, threshold_rows);
      if (count > best_count || residual < best_residual) {
        best_count = count;
        best_residual = residual;
        best = line;
      }
    }
  }
  if (best_count < 2) {
    for (LevelPoint& p : points) p.inlier = false;
    return fit;
  }
  double residual = 0.0;
  int count = MarkInliers(points, best, threshold_rows, residual);
  for (int k = 0; k < kMaxRefinements; ++k) {
    Line refined = best;
    if (!RefitInliers(points, refined)) break;
    if (!(refined.increment >= min_increment && refined.increment <= max_increment)) break;
    int changed = 0;
    for (const LevelPoint& p : points) {
      changed += (std::abs(p.row_px - refined.At(p.disparity_px)) <= threshold_rows) != p.inlier;
    }
    best = refined;
    count = MarkInliers(points, best, threshold_rows, residual);
    if (changed == 0) break;
  }
  if (count < 2) return fit;
  double sq = 0.0;
  for (const LevelPoint& p : points) {
    if (!p.inlier) continue;
    const double r = p.row_px - best.At(p.disparity_px);
    sq += r * r;
  }
  fit.ok = true;
  fit.base_row_px = best.base;
  fit.increment_rows_per_px = best.increment;
  fit.inliers = count;
  fit.rms_residual_rows = std::sqrt(sq / count);
  return fit;
}

}  // namespace xhmap::xh
