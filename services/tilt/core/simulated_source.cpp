#include "services/tilt/core/simulated_source.h"

#include <cmath>

namespace xhmap::tilt {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kHalfPi = 1.57079632679489661923;

double Evaluate(const AxisMotion& m, double t_s) {
  return m.offset_rad + m.amplitude_rad * std::sin(kTwoPi * m.frequency_hz * t_s + m.phase_rad);
}

double Rate(const AxisMotion& m, double t_s) {
  const double w = kTwoPi * m.frequency_hz;
  return m.amplitude_rad * w * std::cos(w * t_s + m.phase_rad);
}

}  // namespace

SimulatedTiltSource::SimulatedTiltSource(const SimulatedSourceOptions& options)
    : options_(options), rng_(options.seed), noise_(0.0, 1.0) {}

geometry::RollPitch SimulatedTiltSource::TrueTilt(double t_s) const {
  geometry::RollPitch rp;
  rp.roll_rad = geometry::WrapAngle(Evaluate(options_.roll, t_s));
  rp.pitch_rad = Evaluate(options_.pitch, t_s);
  return rp;
}

geometry::RollPitch SimulatedTiltSource::TrueRates(double t_s) const {
  return geometry::RollPitch{Rate(options_.roll, t_s), Rate(options_.pitch, t_s)};
}

std::optional<TiltSample> SimulatedTiltSource::Next(double now_s) {
  if (!started_) {
    started_ = true;
    start_s_ = now_s;
  }
  const double t = now_s - start_s_ - options_.lag_s;
  const geometry::RollPitch truth = TrueTilt(t);
  const geometry::RollPitch rates = TrueRates(t);
  // Both draws happen on every call, so the sequence only depends on the
  // seed and the number of calls.
  const double roll_noise = options_.noise_std_rad * noise_(rng_);
  const double pitch_noise = options_.noise_std_rad * noise_(rng_);

  TiltSample s;
  s.stamp_s = now_s;
  s.roll_rad = geometry::WrapAngle(truth.roll_rad + roll_noise);
  s.pitch_rad = truth.pitch_rad + pitch_noise;
  s.accel_mps2 = AccelFromRollPitch(s.roll_rad, s.pitch_rad, options_.gravity_mps2);
  s.has_accel = true;
  s.roll_rate_radps = rates.roll_rad;
  s.pitch_rate_radps = rates.pitch_rad;
  s.has_rates = true;
  if (std::abs(s.pitch_rad) > kHalfPi) {
    // Noise pushed the nose past vertical: report the same "up" direction
    // with pitch back in [-pi/2, pi/2] (and roll turned by pi).
    geometry::RollPitch canonical;
    RollPitchFromAccel(s.accel_mps2, &canonical);
    s.roll_rad = canonical.roll_rad;
    s.pitch_rad = canonical.pitch_rad;
  }
  return s;
}

}  // namespace xhmap::tilt
