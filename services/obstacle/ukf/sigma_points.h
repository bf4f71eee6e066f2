#ifndef XHMAP_UKF_SIGMA_POINTS_H_
#define XHMAP_UKF_SIGMA_POINTS_H_

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace xhmap::ukf {

// How the unscented transform places its sigma points around a mean x with
// covariance P (n = state dimension, L = lower Cholesky factor, L_i its i-th
// column). Points are stored as columns: 0 is the centre, 1..n are x + s L_i,
// n+1..2n are x - s L_i.
enum class SigmaScheme {
  // The paper's (Simon's) 2n symmetric points, s = sqrt(n), weights 1/(2n).
  // No centre point: column 0 is never evaluated and has weight 0.
  kSimon,
  // Julier: 2n+1 points, s = sqrt(n + kappa), W0 = kappa / (n + kappa),
  // Wi = 1 / (2 (n + kappa)); mean and covariance weights are equal.
  kJulier,
  // Van der Merwe's scaled points: lambda = alpha^2 (n + kappa) - n,
  // s = sqrt(n + lambda), Wm0 = lambda / (n + lambda),
  // Wc0 = Wm0 + 1 - alpha^2 + beta, Wi = 1 / (2 (n + lambda)).
  kMerwe,
};

struct SigmaPointOptions {
  SigmaScheme scheme = SigmaScheme::kSimon;
  double alpha = 1.0;  // kMerwe only: spread, in (0, 1] usually.
  double beta = 2.0;   // kMerwe only: 2 is optimal for a Gaussian prior.
  double kappa = 0.0;  // kJulier and kMerwe.
};

const char* ToString(SigmaScheme scheme);

// Returns "" when 'options' define a usable point set for dimension 'n'
// (finite values, n + kappa > 0 for kJulier, alpha > 0 and n + lambda > 0
// for kMerwe), otherwise the reason.
std::string CheckSigmaPointOptions(const SigmaPointOptions& options, int n);

// Weights of the 2n+1 point slots for dimension N.
template <int N>
struct SigmaWeights {
  static constexpr int kSlots = 2 * N + 1;
  int first = 0;       // First slot in use: 1 for kSimon, 0 otherwise.
  double scale = 0.0;  // Points use the square root of scale * P.
  Eigen::Matrix<double, kSlots, 1> mean = Eigen::Matrix<double, kSlots, 1>::Zero();
  Eigen::Matrix<double, kSlots, 1> covariance = Eigen::Matrix<double, kSlots, 1>::Zero();

  int count() const { return kSlots - first; }
};

// Throws std::invalid_argument naming the problem if the options are unusable.
template <int N>
SigmaWeights<N> ComputeSigmaWeights(const SigmaPointOptions& options) {
  static_assert(N >= 1, "state dimension must be positive");
  const std::string problem = CheckSigmaPointOptions(options, N);
  if (!problem.empty()) throw std::invalid_argument("sigma points: " + problem);
  SigmaWeights<N> w;
  const double n = N;
  switch (options.scheme) {
    case SigmaScheme::kSimon:
      w.first = 1;
      w.scale = n;
      w.mean.fill(1.0 / (2.0 * n));
      w.mean[0] = 0.0;
      w.covariance = w.mean;
      break;
    case SigmaScheme::kJulier:
      w.scale = n + options.kappa;
      w.mean.fill(1.0 / (2.0 * w.scale));
      w.mean[0] = options.kappa / w.scale;
      w.covariance = w.mean;
      break;
    case SigmaScheme::kMerwe: {
      const double a2 = options.alpha * options.alpha;
      const double lambda = a2 * (n + options.kappa) - n;
      w.scale = n + lambda;
      w.mean.fill(1.0 / (2.0 * w.scale));
      w.covariance = w.mean;
      w.mean[0] = lambda / w.scale;
      w.covariance[0] = w.mean[0] + 1.0 - a2 + options.beta;
      break;
    }
  }
  return w;
}

// Writes the sigma points of (x, P) into 'points'. Returns false, leaving
// 'points' unspecified, when x or P is not finite or scale * P has no Cholesky
// factor (P not positive definite). Only the lower triangle of P is read.
template <int N>
bool ComputeSigmaPoints(const SigmaWeights<N>& w, const Eigen::Matrix<double, N, 1>& x,
                        const Eigen::Matrix<double, N, N>& P,
                        Eigen::Matrix<double, N, 2 * N + 1>* points) {
  if (!x.allFinite() || !P.allFinite()) return false;
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(w.scale * P);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, N, N> root = llt.matrixL();
  if (!root.allFinite()) return false;
  points->col(0) = x;
  for (int i = 0; i < N; ++i) {
    points->col(1 + i) = x + root.col(i);
    points->col(1 + N + i) = x - root.col(i);
  }
  return true;
}

}  // namespace xhmap::ukf

#endif  // XHMAP_UKF_SIGMA_POINTS_H_
