#ifndef XHMAP_TILT_LOW_PASS_FILTER_H_
#define XHMAP_TILT_LOW_PASS_FILTER_H_

namespace xhmap::tilt {

struct LowPassOptions {
  // First-order cut-off frequency [Hz]; the time constant is 1 / (2 pi f).
  // 0 turns smoothing off (the output follows the input).
  double cutoff_hz = 2.0;
  // [s] memory of the running estimate of the input's noise variance.
  double variance_time_constant_s = 2.0;
  // [rad] input noise assumed until the running estimate has data.
  double initial_std_rad = 0.035;
  // [rad] floor of the reported standard deviations (quantisation, model
  // error): a variance is never reported below min_std_rad^2.
  double min_std_rad = 0.001;
};

// First-order low-pass filter of an angle, exact for any sample spacing:
//   y_k = y_{k-1} + alpha_k * wrap(x_k - y_{k-1}),
//   alpha_k = 1 - exp(-(t_k - t_{k-1}) / tau),
// so a step reaches 1 - exp(-t / tau) at time t whatever the stamps are. The
// difference is wrapped, so an angle crossing +-pi is followed the short way.
//
// Variance: with white input noise of variance s^2 around a slowly moving
// angle, the innovation e_k = x_k - y_{k-1} has E[e^2] = s^2 + P_{k-1}, where
// P is the output variance propagated as P_k = (1 - a)^2 P_{k-1} + a^2 s^2.
// s^2 is tracked as an exponential average of e^2 - P (time constant
// variance_time_constant_s); P settles at a s^2 / (2 - a).
class AngleLowPassFilter {
 public:
  explicit AngleLowPassFilter(const LowPassOptions& options);

  // Feeds angle 'x_rad' measured at 'stamp_s' and returns the filtered angle,
  // in (-pi, pi]. The first sample, and a sample whose stamp is not after the
  // previous one, (re)start the output at x; the noise estimate is kept.
  double Update(double stamp_s, double x_rad);

  // Forgets everything, including the noise estimate.
  void Reset();

  bool initialized() const { return initialized_; }
  double value_rad() const { return value_rad_; }
  // [rad^2] variance of value_rad(), at least min_std_rad^2.
  double variance_rad2() const;
  // [rad^2] estimated variance of the input noise, at least min_std_rad^2.
  double noise_variance_rad2() const { return noise_var_rad2_; }

 private:
  LowPassOptions options_;
  double time_constant_s_ = 0.0;  // 0: smoothing off
  double min_var_rad2_ = 0.0;
  bool initialized_ = false;
  double stamp_s_ = 0.0;
  double value_rad_ = 0.0;
  double output_var_rad2_ = 0.0;
  double noise_var_rad2_ = 0.0;
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_LOW_PASS_FILTER_H_
