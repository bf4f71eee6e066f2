#ifndef XHMAP_SCENE_FLOOR_H_
#define XHMAP_SCENE_FLOOR_H_

#include <vector>

#include <Eigen/Core>

#include "services/camera/scene/scene.h"

namespace xhmap::scene {

// The floor of GroundOptions as ray casting sees it: one plane per piece
// along x, z = z_ref + (x - x_ref) b + y tan(cross_slope) on [lo, hi), and a
// vertical face x = x_i at each step between the heights before and after
// it. Nothing beyond end_x_m.
class Floor {
 public:
  explicit Floor(const GroundOptions& ground);

  // True for the default ground: the plane z = 0 everywhere (then a ray with
  // direction d from height h hits it at -h / d.z, as before the ground had
  // a shape).
  bool flat() const { return flat_; }

  // Parameter t > 0 of the first point of origin + t * direction on the
  // floor (a plane piece or a step face), or +inf when the ray misses it.
  double Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

  // Intersect for the rays origin + t (first + i step), i = 0 .. count - 1:
  // 'depth[i]' = t as float, +inf where the ray misses. One row of an image.
  void IntersectRow(const Eigen::Vector3d& origin, const Eigen::Vector3d& first,
                    const Eigen::Vector3d& step, int count, float* depth) const;

  // Upward unit normal of the piece under 'p' [m], or, when 'p' lies on a
  // step face, the face's normal (+-x) with 'on_step_face' set.
  Eigen::Vector3d NormalAt(const Eigen::Vector3d& p, bool* on_step_face) const;

 private:
  struct Piece {
    double lo_x = 0.0;   // [m]
    double hi_x = 0.0;   // [m]
    double x_ref = 0.0;  // [m] the plane passes through (x_ref, 0, z_ref)
    double z_ref = 0.0;  // [m]
    double b = 0.0;      // rise per metre along x
  };
  struct StepFace {
    double x = 0.0;         // [m]
    double z_before = 0.0;  // [m] heights at y = 0 on either side
    double z_after = 0.0;
  };

  bool flat_ = true;
  double tan_cross_ = 0.0;
  std::vector<Piece> pieces_;
  std::vector<StepFace> faces_;
};

}  // namespace xhmap::scene

#endif  // XHMAP_SCENE_FLOOR_H_
