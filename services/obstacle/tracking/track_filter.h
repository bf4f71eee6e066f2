#ifndef XHMAP_TRACKING_TRACK_FILTER_H_
#define XHMAP_TRACKING_TRACK_FILTER_H_

#include <Eigen/Core>

#include "services/obstacle/ukf/stereo_models.h"

namespace xhmap::tracking {

// How a track's obstacle is assumed to move between frames.
enum class MotionModel {
  // State [X, Z, vX, vZ], white-noise acceleration.
  kConstantVelocity,
  // The paper's 2-state [Z, X]: the obstacle stands still, its position
  // takes a random walk of the configured std per square root of a second.
  kConstantPosition,
};

const char* ToString(MotionModel model);
// State dimension of the model's UKF.
int StateDim(MotionModel model);

// The process noise of one prediction step.
struct ProcessNoise {
  double acceleration_std_mps2 = 1.0;  // constant velocity, per axis
  double position_std_m = 0.05;        // constant position, per axis, [m / sqrt(s)]
};

// One track's UKF under either motion model, with the measurement it
// predicts for this frame. Positions are in the optical frame (X right,
// Z forward), returned in (X, Z) order whatever the model's state order.
class TrackFilter {
 public:
  TrackFilter() = default;
  TrackFilter(MotionModel model, const ukf::SigmaPointOptions& sigma_points);

  // Starts at a triangulated point; a constant-velocity filter starts at
  // rest with 'velocity_std_mps' per axis.
  ukf::Status Reset(const ukf::StereoPoint& point, double velocity_std_mps);
  ukf::Status Predict(double dt_s, const ProcessNoise& noise);
  // Predicts (d, u) from the current state; kept for the accessors below
  // and Update() until the state changes.
  ukf::Status PredictMeasurement(const geometry::StereoIntrinsics& camera, double min_depth_m,
                                 const ukf::StereoMeasurementCovariance& R);
  ukf::Status Update(const ukf::StereoMeasurement& y);

  const ukf::StereoMeasurement& predicted_measurement() const;
  const ukf::StereoMeasurementCovariance& predicted_covariance() const;
  double MahalanobisSquared(const ukf::StereoMeasurement& y) const;

  MotionModel model() const { return model_; }
  Eigen::Vector2d position_xz_m() const;
  Eigen::Matrix2d position_covariance_xz_m2() const;
  // Zero, with zero covariance, for the constant-position model: it has
  // no velocity and asserts none.
  Eigen::Vector2d velocity_xz_mps() const;
  Eigen::Matrix2d velocity_covariance_xz_m2ps2() const;

 private:
  MotionModel model_ = MotionModel::kConstantVelocity;
  ukf::ConstantVelocityFilter velocity_;
  ukf::ConstantVelocityFilter::MeasurementPrediction velocity_prediction_;
  ukf::ConstantPositionFilter position_;
  ukf::ConstantPositionFilter::MeasurementPrediction position_prediction_;
};

}  // namespace xhmap::tracking

#endif  // XHMAP_TRACKING_TRACK_FILTER_H_
