#include "services/obstacle/ukf/stereo_models.h"

namespace xhmap::ukf {

bool IsValidStereoMeasurement(const StereoMeasurement& y) {
  return y.allFinite() && y[kDisparity] > 0.0;
}

Eigen::Matrix4d ConstantVelocityProcessNoise(double dt_s, double accel_std_x_mps2,
                                             double accel_std_z_mps2) {
  const double dt2 = dt_s * dt_s;
  const double pp = 0.25 * dt2 * dt2;
  const double pv = 0.5 * dt2 * dt_s;
  const double vv = dt2;
  const double ax = accel_std_x_mps2 * accel_std_x_mps2;
  const double az = accel_std_z_mps2 * accel_std_z_mps2;
  using M = ConstantVelocityModel;
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  q(M::kX, M::kX) = pp * ax;
  q(M::kX, M::kVx) = q(M::kVx, M::kX) = pv * ax;
  q(M::kVx, M::kVx) = vv * ax;
  q(M::kZ, M::kZ) = pp * az;
  q(M::kZ, M::kVz) = q(M::kVz, M::kZ) = pv * az;
  q(M::kVz, M::kVz) = vv * az;
  return q;
}

bool Triangulate(const geometry::StereoIntrinsics& camera, const StereoMeasurement& y,
                 const StereoMeasurementCovariance& R, StereoPoint* point) {
  if (!IsValid(camera) || !IsValidStereoMeasurement(y) || !R.allFinite()) return false;
  const double d = y[kDisparity];
  const double z = camera.focal_px * camera.baseline_m / d;
  const double x = (y[kColumn] - camera.cx_px) * z / camera.focal_px;
  // Rows (Z, X), columns (d, u).
  Eigen::Matrix2d jacobian;
  jacobian << -z / d, 0.0, -x / d, z / camera.focal_px;
  point->z_m = z;
  point->x_m = x;
  point->covariance = jacobian * R * jacobian.transpose();
  return true;
}

}  // namespace xhmap::ukf
