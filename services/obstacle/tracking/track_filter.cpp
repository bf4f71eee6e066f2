#include "services/obstacle/tracking/track_filter.h"

namespace xhmap::tracking {
namespace {

using Velocity = ukf::ConstantVelocityModel;
using Position = ukf::ConstantPositionModel;

}  // namespace

const char* ToString(MotionModel model) {
  return model == MotionModel::kConstantPosition ? "constant_position" : "constant_velocity";
}

int StateDim(MotionModel model) {
  return model == MotionModel::kConstantPosition ? Position::kStateDim : Velocity::kStateDim;
}

TrackFilter::TrackFilter(MotionModel model, const ukf::SigmaPointOptions& sigma_points)
    : model_(model) {
  if (model_ == MotionModel::kConstantPosition) {
    position_ = ukf::ConstantPositionFilter(sigma_points);
  } else {
    velocity_ = ukf::ConstantVelocityFilter(sigma_points);
  }
}

ukf::Status TrackFilter::Reset(const ukf::StereoPoint& p, double velocity_std_mps) {
  // p.covariance is in (Z, X) order.
  if (model_ == MotionModel::kConstantPosition) {
    return position_.Reset(Eigen::Vector2d(p.z_m, p.x_m), p.covariance);
  }
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  x[Velocity::kX] = p.x_m;
  x[Velocity::kZ] = p.z_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(Velocity::kZ, Velocity::kZ) = p.covariance(0, 0);
  P(Velocity::kX, Velocity::kX) = p.covariance(1, 1);
  P(Velocity::kZ, Velocity::kX) = P(Velocity::kX, Velocity::kZ) = p.covariance(0, 1);
  const double v2 = velocity_std_mps * velocity_std_mps;
  P(Velocity::kVx, Velocity::kVx) = v2;
  P(Velocity::kVz, Velocity::kVz) = v2;
  return velocity_.Reset(x, P);
}

ukf::Status TrackFilter::Predict(double dt_s, const ProcessNoise& noise) {
  if (model_ == MotionModel::kConstantPosition) {
    const double q = noise.position_std_m * noise.position_std_m * dt_s;
    return position_.Predict(Position{}, dt_s, Eigen::Matrix2d(Eigen::Vector2d(q, q).asDiagonal()));
  }
  const Eigen::Matrix4d Q = ukf::ConstantVelocityProcessNoise(dt_s, noise.acceleration_std_mps2,
                                                              noise.acceleration_std_mps2);
  return velocity_.Predict(Velocity{}, dt_s, Q);
}

ukf::Status TrackFilter::PredictMeasurement(const geometry::StereoIntrinsics& camera,
                                            double min_depth_m,
                                            const ukf::StereoMeasurementCovariance& R) {
  if (model_ == MotionModel::kConstantPosition) {
    ukf::ConstantPositionMeasurement h;
    h.camera = camera;
    h.min_depth_m = min_depth_m;
    return position_.PredictMeasurement(h, R, &position_prediction_);
  }
  ukf::ConstantVelocityMeasurement h;
  h.camera = camera;
  h.min_depth_m = min_depth_m;
  return velocity_.PredictMeasurement(h, R, &velocity_prediction_);
}

ukf::Status TrackFilter::Update(const ukf::StereoMeasurement& y) {
  return model_ == MotionModel::kConstantPosition ? position_.Update(position_prediction_, y)
                                                  : velocity_.Update(velocity_prediction_, y);
}

const ukf::StereoMeasurement& TrackFilter::predicted_measurement() const {
  return model_ == MotionModel::kConstantPosition ? position_prediction_.mean
                                                  : velocity_prediction_.mean;
}

const ukf::StereoMeasurementCovariance& TrackFilter::predicted_covariance() const {
  return model_ == MotionModel::kConstantPosition ? position_prediction_.covariance
                                                  : velocity_prediction_.covariance;
}

double TrackFilter::MahalanobisSquared(const ukf::StereoMeasurement& y) const {
  return model_ == MotionModel::kConstantPosition ? position_prediction_.MahalanobisSquared(y)
                                                  : velocity_prediction_.MahalanobisSquared(y);
}

Eigen::Vector2d TrackFilter::position_xz_m() const {
  if (model_ == MotionModel::kConstantPosition) {
    const Eigen::Vector2d& x = position_.state();
    return {x[Position::kX], x[Position::kZ]};
  }
  return velocity_.state().segment<2>(Velocity::kX);
}

Eigen::Matrix2d TrackFilter::position_covariance_xz_m2() const {
  if (model_ == MotionModel::kConstantPosition) {
    // Swaps (Z, X) into (X, Z).
    const Eigen::Matrix2d swap = (Eigen::Matrix2d() << 0.0, 1.0, 1.0, 0.0).finished();
    return swap * position_.covariance() * swap;
  }
  return velocity_.covariance().block<2, 2>(Velocity::kX, Velocity::kX);
}

Eigen::Vector2d TrackFilter::velocity_xz_mps() const {
  if (model_ == MotionModel::kConstantPosition) return Eigen::Vector2d::Zero();
  return velocity_.state().segment<2>(Velocity::kVx);
}

Eigen::Matrix2d TrackFilter::velocity_covariance_xz_m2ps2() const {
  if (model_ == MotionModel::kConstantPosition) return Eigen::Matrix2d::Zero();
  return velocity_.covariance().block<2, 2>(Velocity::kVx, Velocity::kVx);
}

}  // namespace xhmap::tracking
