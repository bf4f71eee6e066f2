#ifndef XHMAP_TILT_TILT_SAMPLE_H_
#define XHMAP_TILT_TILT_SAMPLE_H_

#include <Eigen/Core>

namespace xhmap::tilt {

// Standard gravity [m/s^2].
constexpr double kStandardGravity_mps2 = 9.80665;

// One tilt reading. Angles follow services/common/geometry/stereo_camera.h:
// roll is right-handed about x (positive: left side up), pitch right-handed
// about y (positive: nose down), both of the frame the sample is expressed
// in: the sensor frame for what a TiltSource returns, base_link (REP-103:
// x forward, y left, z up) for what TiltEstimator returns.
struct TiltSample {
  double stamp_s = 0.0;    // [s] time of the measurement on the caller's clock
  double roll_rad = 0.0;   // [rad] in (-pi, pi]
  double pitch_rad = 0.0;  // [rad] in [-pi/2, pi/2]
  // [m/s^2] specific force: an accelerometer at rest reads +g along "up".
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
  bool has_accel = false;  // accel_mps2 holds a (measured or simulated) reading
  // [rad/s] rates of roll and pitch (the angles' time derivatives) when the
  // source measures them (a gyro, or the simulation's motion).
  double roll_rate_radps = 0.0;
  double pitch_rate_radps = 0.0;
  bool has_rates = false;
  // [rad^2] variances of roll and pitch; 0 means "not estimated", as in
  // sensor_msgs/Imu. Sources leave them 0, TiltEstimator fills them in.
  double roll_var_rad2 = 0.0;
  double pitch_var_rad2 = 0.0;
};

// Why a sample, quaternion or vector could not be used.
enum class SampleStatus {
  kOk,
  kNonFinite,        // NaN or infinity in a value or the stamp
  kDegenerate,       // norm too small to define a direction
  kAccelOutOfRange,  // |accel| too far from gravity to trust its direction
};

// Short lower-case description, for logs and diagnostics.
const char* ToString(SampleStatus status);

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_TILT_SAMPLE_H_
