#include "services/tilt/core/tilt_estimator.h"

#include <cmath>

#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {
namespace {

// [s] step of the central difference that carries rates into the body.
constexpr double kRateStepS = 1e-3;

// Body roll and pitch of a sensor at (roll, pitch) in the sensor frame.
bool BodyTilt(const Eigen::Matrix3d& sensor_to_body, double roll_rad, double pitch_rad,
              geometry::RollPitch* body) {
  return RollPitchFromAccel(sensor_to_body * AccelFromRollPitch(roll_rad, pitch_rad, 1.0), body) ==
         SampleStatus::kOk;
}

// The body's roll and pitch rates for sensor rates at sensor tilt
// (roll, pitch): the mounting's map differentiated numerically, so any
// mounting rotation is handled. False where the map is degenerate.
bool BodyRates(const Eigen::Matrix3d& sensor_to_body, double roll_rad, double pitch_rad,
               double roll_rate, double pitch_rate, geometry::RollPitch* rates) {
  const double h = kRateStepS;
  geometry::RollPitch ahead, behind;
  if (!BodyTilt(sensor_to_body, roll_rad + h * roll_rate, pitch_rad + h * pitch_rate, &ahead) ||
      !BodyTilt(sensor_to_body, roll_rad - h * roll_rate, pitch_rad - h * pitch_rate, &behind)) {
    return false;
  }
  rates->roll_rad = geometry::WrapAngle(ahead.roll_rad - behind.roll_rad) / (2.0 * h);
  rates->pitch_rad = (ahead.pitch_rad - behind.pitch_rad) / (2.0 * h);
  return std::isfinite(rates->roll_rad) && std::isfinite(rates->pitch_rad);
}

}  // namespace

TiltEstimator::TiltEstimator(const TiltEstimatorOptions& options)
    : options_(options), roll_filter_(options.filter), pitch_filter_(options.filter) {}

void TiltEstimator::Reset() {
  roll_filter_.Reset();
  pitch_filter_.Reset();
}

SampleStatus TiltEstimator::Update(const TiltSample& raw, TiltSample* out) {
  if (!std::isfinite(raw.stamp_s)) return SampleStatus::kNonFinite;

  Eigen::Vector3d up_body;
  Eigen::Vector3d accel_body = Eigen::Vector3d::Zero();
  if (raw.has_accel) {
    if (!raw.accel_mps2.allFinite()) return SampleStatus::kNonFinite;
    const double norm = raw.accel_mps2.norm();
    if (norm < kMinAccelNorm_mps2) return SampleStatus::kDegenerate;
    if (options_.max_accel_deviation_mps2 > 0.0 &&
        std::abs(norm - options_.gravity_mps2) > options_.max_accel_deviation_mps2) {
      return SampleStatus::kAccelOutOfRange;
    }
    accel_body = options_.sensor_to_body * raw.accel_mps2;
    up_body = accel_body;
  } else {
    if (!std::isfinite(raw.roll_rad) || !std::isfinite(raw.pitch_rad)) {
      return SampleStatus::kNonFinite;
    }
    up_body = options_.sensor_to_body * AccelFromRollPitch(raw.roll_rad, raw.pitch_rad, 1.0);
  }

  geometry::RollPitch rp;
  const SampleStatus status = RollPitchFromAccel(up_body, &rp);
  if (status != SampleStatus::kOk) return status;

  TiltSample body;
  body.stamp_s = raw.stamp_s;
  body.roll_rad = roll_filter_.Update(raw.stamp_s, rp.roll_rad);
  body.pitch_rad = pitch_filter_.Update(raw.stamp_s, rp.pitch_rad);
  body.accel_mps2 = accel_body;
  body.has_accel = raw.has_accel;
  body.roll_var_rad2 = roll_filter_.variance_rad2();
  body.pitch_var_rad2 = pitch_filter_.variance_rad2();
  if (raw.has_rates && std::isfinite(raw.roll_rate_radps) && std::isfinite(raw.pitch_rate_radps)) {
    // Linearised at the sensor tilt the sample's "up" direction gives.
    geometry::RollPitch sensor;
    const SampleStatus tilt_status =
        raw.has_accel
            ? RollPitchFromAccel(raw.accel_mps2, &sensor)
            : RollPitchFromAccel(AccelFromRollPitch(raw.roll_rad, raw.pitch_rad, 1.0), &sensor);
    geometry::RollPitch rates;
    if (tilt_status == SampleStatus::kOk &&
        BodyRates(options_.sensor_to_body, sensor.roll_rad, sensor.pitch_rad, raw.roll_rate_radps,
                  raw.pitch_rate_radps, &rates)) {
      body.roll_rate_radps = rates.roll_rad;
      body.pitch_rate_radps = rates.pitch_rad;
      body.has_rates = true;
    }
  }
  *out = body;
  return SampleStatus::kOk;
}

}  // namespace xhmap::tilt
