#ifndef XHMAP_TILT_TILT_ESTIMATOR_H_
#define XHMAP_TILT_TILT_ESTIMATOR_H_

#include <Eigen/Core>

#include "services/tilt/core/low_pass_filter.h"
#include "services/tilt/core/tilt_sample.h"

namespace xhmap::tilt {

struct TiltEstimatorOptions {
  // Mounting of the sensor on the body: v_body = sensor_to_body * v_sensor.
  // For a sensor whose axes are rotated by fixed-axis roll, pitch, yaw from
  // base_link (URDF "rpy"), use geometry::RotationFromRollPitchYaw(roll, pitch, yaw).
  Eigen::Matrix3d sensor_to_body = Eigen::Matrix3d::Identity();
  LowPassOptions filter;                        // applied to roll and pitch alike
  double gravity_mps2 = kStandardGravity_mps2;  // [m/s^2]
  // [m/s^2] an accelerometer reading whose magnitude differs from gravity by
  // more than this is refused (the body accelerates, so the reading is not
  // the gravity direction); 0 accepts every magnitude.
  double max_accel_deviation_mps2 = 0.0;
};

// Turns raw readings of a TiltSource (sensor frame) into filtered roll and
// pitch of base_link with variances.
class TiltEstimator {
 public:
  explicit TiltEstimator(const TiltEstimatorOptions& options);

  // A raw sample with has_accel is used through its specific force (rotated
  // into the body); one without, through the "up" direction its roll and
  // pitch give, rotated the same way. On kOk writes the body-frame sample to
  // 'out' (accel_mps2 rotated but not filtered, rates carried into the body
  // unfiltered when the raw sample has them); otherwise leaves the filter
  // and 'out' untouched.
  SampleStatus Update(const TiltSample& raw, TiltSample* out);

  void Reset();

  const TiltEstimatorOptions& options() const { return options_; }

 private:
  TiltEstimatorOptions options_;
  AngleLowPassFilter roll_filter_;
  AngleLowPassFilter pitch_filter_;
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_TILT_ESTIMATOR_H_
