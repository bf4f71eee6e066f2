#ifndef XHMAP_UKF_STEREO_MODELS_H_
#define XHMAP_UKF_STEREO_MODELS_H_

#include <cmath>

#include <Eigen/Core>

#include "services/common/geometry/stereo_camera.h"
#include "services/obstacle/ukf/unscented_kalman_filter.h"

namespace xhmap::ukf {

// Measurement y = (d, u): disparity and column [px].
inline constexpr int kMeasurementDim = 2;
inline constexpr int kDisparity = 0;
inline constexpr int kColumn = 1;
using StereoMeasurement = Eigen::Vector2d;
using StereoMeasurementCovariance = Eigen::Matrix2d;

// A stereo measurement the models can explain: d > 0, both finite.
bool IsValidStereoMeasurement(const StereoMeasurement& y);

// The paper's model: a static point, state [Z, X] [m] in the left camera's
// optical frame (Z forward, X right). f(x, dt) = x.
struct ConstantPositionModel {
  static constexpr int kStateDim = 2;
  static constexpr int kZ = 0;
  static constexpr int kX = 1;
  using State = Eigen::Vector2d;
  State operator()(const State& x, double /*dt_s*/) const { return x; }
};

// A point moving at constant velocity: state [X, Z, vX, vZ] ([m], [m/s]).
struct ConstantVelocityModel {
  static constexpr int kStateDim = 4;
  static constexpr int kX = 0;
  static constexpr int kZ = 1;
  static constexpr int kVx = 2;
  static constexpr int kVz = 3;
  using State = Eigen::Vector4d;
  State operator()(const State& x, double dt_s) const {
    State next = x;
    next[kX] += dt_s * x[kVx];
    next[kZ] += dt_s * x[kVz];
    return next;
  }
};

// Discrete white-noise acceleration: per axis sigma_a^2 [dt^4/4, dt^3/2;
// dt^3/2, dt^2] on (position, velocity); accelerations in [m/s^2].
Eigen::Matrix4d ConstantVelocityProcessNoise(double dt_s, double accel_std_x_mps2,
                                             double accel_std_z_mps2);

// Thales: d = f B / Z, u = f X / Z + cx. Refuses (returns false) a state
// with Z below min_depth_m, NaN included, so no sigma point behind or at the
// camera produces Inf or NaN.
template <int kZIndex, int kXIndex>
struct StereoMeasurementModel {
  geometry::StereoIntrinsics camera;
  double min_depth_m = 1e-3;  // [m]

  template <typename Derived>
  bool operator()(const Eigen::MatrixBase<Derived>& x, StereoMeasurement* y) const {
    const double z = x[kZIndex];
    if (!(z >= min_depth_m)) return false;
    (*y)[kDisparity] = camera.focal_px * camera.baseline_m / z;
    (*y)[kColumn] = camera.focal_px * x[kXIndex] / z + camera.cx_px;
    return true;
  }
};

using ConstantPositionMeasurement =
    StereoMeasurementModel<ConstantPositionModel::kZ, ConstantPositionModel::kX>;
using ConstantVelocityMeasurement =
    StereoMeasurementModel<ConstantVelocityModel::kZ, ConstantVelocityModel::kX>;

using ConstantPositionFilter = UnscentedKalmanFilter<2, kMeasurementDim>;
using ConstantVelocityFilter = UnscentedKalmanFilter<4, kMeasurementDim>;

// A point from one stereo measurement and its first-order covariance.
struct StereoPoint {
  double z_m = 0.0;
  double x_m = 0.0;
  // Covariance of (Z, X) [m^2], J R J^T with J = d(Z, X) / d(d, u).
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
};

// Inverts the measurement model; false when the camera or the measurement
// is invalid (d <= 0 included). 'R' is the covariance of (d, u) [px^2].
bool Triangulate(const geometry::StereoIntrinsics& camera, const StereoMeasurement& y,
                 const StereoMeasurementCovariance& R, StereoPoint* point);

}  // namespace xhmap::ukf

#endif  // XHMAP_UKF_STEREO_MODELS_H_
