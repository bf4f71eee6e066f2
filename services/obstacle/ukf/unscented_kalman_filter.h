#ifndef XHMAP_UKF_UNSCENTED_KALMAN_FILTER_H_
#define XHMAP_UKF_UNSCENTED_KALMAN_FILTER_H_

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "services/obstacle/ukf/sigma_points.h"

namespace xhmap::ukf {

// Outcome of a filter step. On anything but kOk the filter's state and
// covariance are exactly what they were before the call.
enum class Status {
  kOk = 0,
  // dt negative or not finite, Q, R or an initial state not finite.
  kInvalidArgument,
  // The measurement has a NaN or infinite component.
  kInvalidMeasurement,
  // No Cholesky factor: of P when drawing sigma points, of the innovation
  // covariance S, or of the posterior covariance (it lost definiteness).
  kNotPositiveDefinite,
  // The measurement model refused a sigma point (e.g. a depth Z <= 0).
  kOutsideModelDomain,
  // The state or measurement model returned NaN or Inf.
  kNonFiniteResult,
};

const char* ToString(Status status);

// Unscented Kalman filter over fixed-size Eigen types: N states, M
// measurements. Models are passed to each call, so one filter can be used
// with per-frame parameters (e.g. the camera of each frame):
//   State model       f(const State& x, double dt_s) -> State
//   Measurement model h(const State& x, Measurement* y) -> bool
// h returns false when x is outside its domain; y is then ignored.
//
// Predict draws sigma points from the posterior, passes them through f and
// adds Q. The measurement update draws sigma points again from the predicted
// state and covariance (as filterpy does), passes them through h and adds R.
// Nothing here allocates on the heap.
template <int N, int M>
class UnscentedKalmanFilter {
 public:
  static_assert(N >= 1 && M >= 1, "dimensions must be positive");
  using State = Eigen::Matrix<double, N, 1>;
  using StateCovariance = Eigen::Matrix<double, N, N>;
  using Measurement = Eigen::Matrix<double, M, 1>;
  using MeasurementCovariance = Eigen::Matrix<double, M, M>;
  using CrossCovariance = Eigen::Matrix<double, N, M>;
  using SigmaPoints = Eigen::Matrix<double, N, 2 * N + 1>;
  using MeasurementSigmaPoints = Eigen::Matrix<double, M, 2 * N + 1>;

  // The measurement predicted from the current state; it stays valid for
  // Update() only while the state is not changed in between.
  struct MeasurementPrediction {
    Measurement mean = Measurement::Zero();                            // y^-
    MeasurementCovariance covariance = MeasurementCovariance::Zero();  // S = Pyy + R
    CrossCovariance cross_covariance = CrossCovariance::Zero();        // Pxy
    Eigen::LLT<MeasurementCovariance> covariance_llt{MeasurementCovariance::Identity()};

    // (y - y^-)^T S^-1 (y - y^-); +Inf for a non-finite y.
    double MahalanobisSquared(const Measurement& y) const {
      if (!y.allFinite()) return INFINITY;
      const Measurement innovation = y - mean;
      return innovation.dot(covariance_llt.solve(innovation));
    }
  };

  // Throws std::invalid_argument if 'options' are unusable for N states.
  explicit UnscentedKalmanFilter(const SigmaPointOptions& options = {})
      : weights_(ComputeSigmaWeights<N>(options)) {}

  // Replaces the state. Rejected (state kept) when x or P is not finite
  // (kInvalidArgument) or P is not positive definite (kNotPositiveDefinite).
  Status Reset(const State& x, const StateCovariance& P) {
    if (!x.allFinite() || !P.allFinite()) return Status::kInvalidArgument;
    const StateCovariance symmetric = 0.5 * (P + P.transpose());
    if (Eigen::LLT<StateCovariance>(symmetric).info() != Eigen::Success) {
      return Status::kNotPositiveDefinite;
    }
    x_ = x;
    P_ = symmetric;
    return Status::kOk;
  }

  // Time update over dt_s >= 0 seconds with process noise Q added once.
  template <typename F>
  Status Predict(const F& f, double dt_s, const StateCovariance& Q) {
    if (!std::isfinite(dt_s) || dt_s < 0.0 || !Q.allFinite()) return Status::kInvalidArgument;
    SigmaPoints points;
    if (!ComputeSigmaPoints<N>(weights_, x_, P_, &points)) return Status::kNotPositiveDefinite;
    SigmaPoints propagated = SigmaPoints::Zero();
    for (int i = weights_.first; i < kSlots; ++i) {
      propagated.col(i) = f(State(points.col(i)), dt_s);
    }
    if (!propagated.allFinite()) return Status::kNonFiniteResult;
    const State mean = WeightedMean<N>(propagated);
    StateCovariance covariance = Q;
    for (int i = weights_.first; i < kSlots; ++i) {
      const State e = propagated.col(i) - mean;
      covariance.noalias() += weights_.covariance[i] * e * e.transpose();
    }
    covariance = 0.5 * (covariance + covariance.transpose());
    if (!mean.allFinite() || !covariance.allFinite()) return Status::kNonFiniteResult;
    x_ = mean;
    P_ = covariance;
    return Status::kOk;
  }

  // Predicts the measurement of the current state, for gating or Update().
  // 'out' is written only on kOk.
  template <typename H>
  Status PredictMeasurement(const H& h, const MeasurementCovariance& R,
                            MeasurementPrediction* out) const {
    if (!R.allFinite()) return Status::kInvalidArgument;
    SigmaPoints points;
    if (!ComputeSigmaPoints<N>(weights_, x_, P_, &points)) return Status::kNotPositiveDefinite;
    MeasurementSigmaPoints measured = MeasurementSigmaPoints::Zero();
    for (int i = weights_.first; i < kSlots; ++i) {
      Measurement y;
      if (!h(State(points.col(i)), &y)) return Status::kOutsideModelDomain;
      if (!y.allFinite()) return Status::kNonFiniteResult;
      measured.col(i) = y;
    }
    const Measurement mean = WeightedMean<M>(measured);
    MeasurementCovariance covariance = R;
    CrossCovariance cross = CrossCovariance::Zero();
    for (int i = weights_.first; i < kSlots; ++i) {
      const Measurement ey = measured.col(i) - mean;
      const State ex = points.col(i) - x_;
      covariance.noalias() += weights_.covariance[i] * ey * ey.transpose();
      cross.noalias() += weights_.covariance[i] * ex * ey.transpose();
    }
    covariance = 0.5 * (covariance + covariance.transpose());
    if (!covariance.allFinite() || !cross.allFinite()) return Status::kNonFiniteResult;
    out->covariance_llt.compute(covariance);
    if (out->covariance_llt.info() != Eigen::Success) return Status::kNotPositiveDefinite;
    out->mean = mean;
    out->covariance = covariance;
    out->cross_covariance = cross;
    return Status::kOk;
  }

  // Measurement update with a prediction made from the current state.
  Status Update(const MeasurementPrediction& prediction, const Measurement& y) {
    if (!y.allFinite()) return Status::kInvalidMeasurement;
    // K = Pxy S^-1, computed as (S^-1 Pxy^T)^T since S is symmetric.
    const CrossCovariance gain =
        prediction.covariance_llt.solve(prediction.cross_covariance.transpose()).transpose();
    const State x = x_ + gain * (y - prediction.mean);
    StateCovariance P = P_ - gain * prediction.covariance * gain.transpose();
    P = 0.5 * (P + P.transpose());
    if (!x.allFinite() || !P.allFinite()) return Status::kNonFiniteResult;
    if (Eigen::LLT<StateCovariance>(P).info() != Eigen::Success) {
      return Status::kNotPositiveDefinite;
    }
    x_ = x;
    P_ = P;
    return Status::kOk;
  }

  // PredictMeasurement() followed by Update().
  template <typename H>
  Status Update(const H& h, const Measurement& y, const MeasurementCovariance& R) {
    if (!y.allFinite()) return Status::kInvalidMeasurement;
    MeasurementPrediction prediction;
    const Status status = PredictMeasurement(h, R, &prediction);
    if (status != Status::kOk) return status;
    return Update(prediction, y);
  }

  const State& state() const { return x_; }
  const StateCovariance& covariance() const { return P_; }
  const SigmaWeights<N>& weights() const { return weights_; }

 private:
  static constexpr int kSlots = 2 * N + 1;

  // Sum of Wm_i X_i written as X_ref + sum Wm_i (X_i - X_ref), exact since the
  // weights sum to 1; it avoids the cancellation of large opposite weights
  // (Merwe points with a small alpha).
  template <int D>
  Eigen::Matrix<double, D, 1> WeightedMean(const Eigen::Matrix<double, D, kSlots>& points) const {
    const Eigen::Matrix<double, D, 1> reference = points.col(weights_.first);
    Eigen::Matrix<double, D, 1> offset = Eigen::Matrix<double, D, 1>::Zero();
    for (int i = weights_.first + 1; i < kSlots; ++i) {
      offset += weights_.mean[i] * (points.col(i) - reference);
    }
    return reference + offset;
  }

  SigmaWeights<N> weights_;
  State x_ = State::Zero();
  StateCovariance P_ = StateCovariance::Identity();
};

}  // namespace xhmap::ukf

#endif  // XHMAP_UKF_UNSCENTED_KALMAN_FILTER_H_
