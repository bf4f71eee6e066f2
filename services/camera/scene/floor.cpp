#include "services/camera/scene/floor.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace xhmap::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Hits this close [m] beyond the end of a piece or a face still count, so
// that no ray slips through the seam between two of them by rounding.
constexpr double kSeamM = 1e-9;
// A floor point this close to a step's x (relative, about the rounding of
// a depth stored as float) is on its face when its height lies between the
// step's two heights, farther than kOnFaceM from both.
constexpr double kOnFaceRelative = 1e-6;
constexpr double kOnFaceM = 1e-6;

// Height of the floor profile at x [m] (y = 0), the floor's end ignored.
double ProfileHeight(const GroundOptions& g, double x) {
  double z = 0.0;
  for (std::size_t i = 0; i < g.segments.size(); ++i) {
    const FloorSegment& s = g.segments[i];
    if (x < s.start_x_m) break;
    const double next = i + 1 < g.segments.size() ? g.segments[i + 1].start_x_m : kInf;
    z += s.step_m + (std::min(x, next) - s.start_x_m) * std::tan(s.slope_rad);
  }
  return z;
}

}  // namespace

double FloorHeightAt(const GroundOptions& ground, double x, double y) {
  if (x > ground.end_x_m) return std::numeric_limits<double>::quiet_NaN();
  return BaseHeightAt(ground, x, y);
}

double BaseHeightAt(const GroundOptions& ground, double x, double y) {
  return ProfileHeight(ground, x) + y * std::tan(ground.cross_slope_rad);
}

Floor::Floor(const GroundOptions& ground) : tan_cross_(std::tan(ground.cross_slope_rad)) {
  const double end = ground.end_x_m;
  // The piece being built: height z_ref + (x - x_ref) b from lo_x on.
  double lo_x = -kInf, x_ref = 0.0, z_ref = 0.0, b = 0.0;
  for (const FloorSegment& s : ground.segments) {
    if (s.start_x_m >= end) break;
    const double z_before = z_ref + (s.start_x_m - x_ref) * b;
    pieces_.push_back(Piece{lo_x, s.start_x_m, x_ref, z_ref, b});
    lo_x = x_ref = s.start_x_m;
    z_ref = z_before + s.step_m;
    b = std::tan(s.slope_rad);
    if (s.step_m != 0.0) faces_.push_back(StepFace{s.start_x_m, z_before, z_ref});
  }
  pieces_.push_back(Piece{lo_x, end, x_ref, z_ref, b});
  flat_ = faces_.empty() && tan_cross_ == 0.0 && end == kInf &&
          std::all_of(pieces_.begin(), pieces_.end(),
                      [](const Piece& p) { return p.b == 0.0 && p.z_ref == 0.0; });
}

double Floor::Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  double best = kInf;
  const double cross_d = d.z() - tan_cross_ * d.y();
  const double cross_o = tan_cross_ * o.y() - o.z();
  for (const Piece& p : pieces_) {
    // o.z + t d.z = z_ref + (o.x + t d.x - x_ref) b + (o.y + t d.y) tan(cross).
    const double t = (p.z_ref + (o.x() - p.x_ref) * p.b + cross_o) / (cross_d - p.b * d.x());
    if (!(t > 0.0 && t < best)) continue;
    const double x = o.x() + t * d.x();
    if (x >= p.lo_x - kSeamM && x <= p.hi_x + kSeamM) best = t;
  }
  for (const StepFace& f : faces_) {
    const double t = (f.x - o.x()) / d.x();
    if (!(t > 0.0 && t < best)) continue;
    const double z_cross = tan_cross_ * (o.y() + t * d.y());
    const double z = o.z() + t * d.z() - z_cross;
    if (z >= std::min(f.z_before, f.z_after) - kSeamM &&
        z <= std::max(f.z_before, f.z_after) + kSeamM) {
      best = t;
    }
  }
  return best;
}

void Floor::IntersectRow(const Eigen::Vector3d& o, const Eigen::Vector3d& first,
                         const Eigen::Vector3d& step, int count, float* depth) const {
  // What Intersect computes, with every term that is the same along the row
  // (numerators) or linear in i (denominators, ray coordinates) set up once.
  struct PieceTerms {
    double numerator, denominator0, denominator_step, lo_x, hi_x;
  };
  struct FaceTerms {
    double dx_to_face, z_lo, z_hi;
  };
  const double cross_o = tan_cross_ * o.y() - o.z();
  const double cross_d0 = first.z() - tan_cross_ * first.y();
  const double cross_step = step.z() - tan_cross_ * step.y();
  std::vector<PieceTerms> pieces;
  pieces.reserve(pieces_.size());
  for (const Piece& p : pieces_) {
    pieces.push_back(PieceTerms{p.z_ref + (o.x() - p.x_ref) * p.b + cross_o,
                                cross_d0 - p.b * first.x(), cross_step - p.b * step.x(),
                                p.lo_x - kSeamM, p.hi_x + kSeamM});
  }
  std::vector<FaceTerms> faces;
  faces.reserve(faces_.size());
  for (const StepFace& f : faces_) {
    faces.push_back(FaceTerms{f.x - o.x(), std::min(f.z_before, f.z_after) - kSeamM,
                              std::max(f.z_before, f.z_after) + kSeamM});
  }
  constexpr double kMaxFloat = std::numeric_limits<float>::max();
  for (int i = 0; i < count; ++i) {
    const double dx = first.x() + i * step.x();
    double best = kInf;
    for (const PieceTerms& p : pieces) {
      const double t = p.numerator / (p.denominator0 + i * p.denominator_step);
      if (!(t > 0.0 && t < best)) continue;
      const double x = o.x() + t * dx;
      if (x >= p.lo_x && x <= p.hi_x) best = t;
    }
    if (!faces.empty()) {
      // Height above z = y tan(cross) of the ray at t: -cross_o + t cross_d.
      const double cross_d = cross_d0 + i * cross_step;
      for (const FaceTerms& f : faces) {
        const double t = f.dx_to_face / dx;
        if (!(t > 0.0 && t < best)) continue;
        const double z = t * cross_d - cross_o;
        if (z >= f.z_lo && z <= f.z_hi) best = t;
      }
    }
    depth[i] =
        best <= kMaxFloat ? static_cast<float>(best) : std::numeric_limits<float>::infinity();
  }
}

Eigen::Vector3d Floor::NormalAt(const Eigen::Vector3d& p, bool* on_step_face) const {
  const double z = p.z() - tan_cross_ * p.y();
  for (const StepFace& f : faces_) {
    if (std::abs(p.x() - f.x) < kOnFaceRelative * (1.0 + std::abs(f.x)) &&
        z > std::min(f.z_before, f.z_after) + kOnFaceM &&
        z < std::max(f.z_before, f.z_after) - kOnFaceM) {
      *on_step_face = true;
      // A kerb up faces the camera (-x), a step down faces away.
      return Eigen::Vector3d(f.z_after > f.z_before ? -1.0 : 1.0, 0.0, 0.0);
    }
  }
  *on_step_face = false;
  const auto piece =
      std::find_if(pieces_.begin(), pieces_.end(), [&](const Piece& q) { return p.x() < q.hi_x; });
  const double b = piece == pieces_.end() ? pieces_.back().b : piece->b;
  return Eigen::Vector3d(-b, -tan_cross_, 1.0).normalized();
}

}  // namespace xhmap::scene
