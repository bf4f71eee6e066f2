#include "services/tilt/core/tilt_estimator.h"

#include <cmath>

#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {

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
  *out = body;
  return SampleStatus::kOk;
}

}  // namespace xhmap::tilt
