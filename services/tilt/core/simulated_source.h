#ifndef XHMAP_TILT_SIMULATED_SOURCE_H_
#define XHMAP_TILT_SIMULATED_SOURCE_H_

#include <cstdint>
#include <random>

#include "services/tilt/core/accel_tilt.h"
#include "services/tilt/core/tilt_source.h"

namespace xhmap::tilt {

// angle(t) = offset + amplitude * sin(2 pi frequency t + phase).
struct AxisMotion {
  double offset_rad = 0.0;     // [rad]
  double amplitude_rad = 0.0;  // [rad]
  double frequency_hz = 0.0;   // [Hz]
  double phase_rad = 0.0;      // [rad]
};

struct SimulatedSourceOptions {
  AxisMotion roll;
  AxisMotion pitch;
  double noise_std_rad = 0.0;                   // [rad] Gaussian noise added to each angle
  std::uint64_t seed = 1;                       // same seed and call times, same samples
  double gravity_mps2 = kStandardGravity_mps2;  // [m/s^2]
  // [s] >= 0: a sample at t reports the angles (and rates) of t - lag_s,
  // stamped t, as a lagging tilt filter does.
  double lag_s = 0.0;
};

// A sensor that tilts as configured, t counted from the first Next() call.
// Each sample carries the noisy angles, their noise-free rates and the
// specific force a resting accelerometer with exactly those angles would
// read (AccelFromRollPitch).
class SimulatedTiltSource : public TiltSource {
 public:
  explicit SimulatedTiltSource(const SimulatedSourceOptions& options);

  std::optional<TiltSample> Next(double now_s) override;

  // Noise-free roll and pitch at 't_s' [s] after the first call.
  geometry::RollPitch TrueTilt(double t_s) const;
  // Their rates [rad/s] at 't_s'.
  geometry::RollPitch TrueRates(double t_s) const;

 private:
  SimulatedSourceOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  bool started_ = false;
  double start_s_ = 0.0;
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_SIMULATED_SOURCE_H_
