#include "services/tilt/core/low_pass_filter.h"

#include <algorithm>
#include <cmath>

#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

// Weight of a new sample after 'dt_s' for a first-order lag of 'tau_s';
// tau 0 means no lag.
double Blend(double dt_s, double tau_s) {
  if (tau_s <= 0.0) return 1.0;
  return -std::expm1(-dt_s / tau_s);
}

}  // namespace

AngleLowPassFilter::AngleLowPassFilter(const LowPassOptions& options)
    : options_(options),
      time_constant_s_(options.cutoff_hz > 0.0 ? 1.0 / (kTwoPi * options.cutoff_hz) : 0.0),
      min_var_rad2_(options.min_std_rad * options.min_std_rad) {
  Reset();
}

void AngleLowPassFilter::Reset() {
  initialized_ = false;
  stamp_s_ = 0.0;
  value_rad_ = 0.0;
  noise_var_rad2_ = std::max(options_.initial_std_rad * options_.initial_std_rad, min_var_rad2_);
  output_var_rad2_ = noise_var_rad2_;
}

double AngleLowPassFilter::Update(double stamp_s, double x_rad) {
  if (!initialized_ || !(stamp_s > stamp_s_)) {
    initialized_ = true;
    stamp_s_ = stamp_s;
    value_rad_ = geometry::WrapAngle(x_rad);
    output_var_rad2_ = noise_var_rad2_;
    return value_rad_;
  }
  const double dt_s = stamp_s - stamp_s_;
  stamp_s_ = stamp_s;

  const double e = geometry::WrapAngle(x_rad - value_rad_);
  const double beta = Blend(dt_s, options_.variance_time_constant_s);
  noise_var_rad2_ += beta * (e * e - output_var_rad2_ - noise_var_rad2_);
  noise_var_rad2_ = std::max(noise_var_rad2_, min_var_rad2_);

  const double alpha = Blend(dt_s, time_constant_s_);
  value_rad_ = geometry::WrapAngle(value_rad_ + alpha * e);
  const double keep = 1.0 - alpha;
  output_var_rad2_ = keep * keep * output_var_rad2_ + alpha * alpha * noise_var_rad2_;
  return value_rad_;
}

double AngleLowPassFilter::variance_rad2() const {
  return std::max(output_var_rad2_, min_var_rad2_);
}

}  // namespace xhmap::tilt
