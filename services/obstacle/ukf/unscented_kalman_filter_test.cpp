#include "services/obstacle/ukf/unscented_kalman_filter.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "services/common/testing/allocation_counter.h"
#include "services/obstacle/ukf/sigma_schemes_testing.h"
#include "services/obstacle/ukf/stereo_models.h"

namespace xhmap::ukf {
namespace {

constexpr double kPrecision = 1e-9;

using Filter4 = UnscentedKalmanFilter<4, 2>;
using Matrix4x2 = Eigen::Matrix<double, 4, 2>;

template <typename A, typename B>
void ExpectNear(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tolerance,
                const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (int r = 0; r < a.rows(); ++r) {
    for (int c = 0; c < a.cols(); ++c) {
      EXPECT_NEAR(a(r, c), b(r, c), tolerance) << what << " (" << r << ", " << c << ")";
    }
  }
}

// A linear constant-velocity system observed linearly: F, H, Q, R.
struct LinearSystem {
  double dt = 0.1;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  Eigen::Matrix<double, 2, 4> H;
  Eigen::Matrix4d Q;
  Eigen::Matrix2d R;

  LinearSystem() {
    F(0, 2) = F(1, 3) = dt;
    H << 1.0, 0.5, 0.0, 0.0, -0.3, 2.0, 0.1, 0.0;
    Q = ConstantVelocityProcessNoise(dt, 0.7, 1.3) + 1e-4 * Eigen::Matrix4d::Identity();
    R << 0.04, 0.01, 0.01, 0.09;
  }
  Eigen::Vector4d f(const Eigen::Vector4d& x, double) const { return F * x; }
  bool h(const Eigen::Vector4d& x, Eigen::Vector2d* y) const {
    *y = H * x;
    return true;
  }
};

class LinearEquivalenceTest : public ::testing::TestWithParam<SigmaPointOptions> {};

// With linear models the unscented transform is exact, so every scheme must
// give the Kalman filter's numbers.
TEST_P(LinearEquivalenceTest, MatchesLinearKalmanFilter) {
  const LinearSystem sys;
  Eigen::Vector4d x(1.0, 4.0, 0.3, -0.2);
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  P(0, 1) = P(1, 0) = 0.3;
  P(2, 2) = 0.5;
  Filter4 ukf(GetParam());
  ASSERT_EQ(ukf.Reset(x, P), Status::kOk);

  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const auto f = [&](const Eigen::Vector4d& s, double dt) { return sys.f(s, dt); };
  const auto h = [&](const Eigen::Vector4d& s, Eigen::Vector2d* y) { return sys.h(s, y); };
  for (int step = 0; step < 8; ++step) {
    const Eigen::Vector2d y(normal(rng) + 3.0, normal(rng) + 7.0);
    // Reference Kalman filter.
    x = sys.F * x;
    P = sys.F * P * sys.F.transpose() + sys.Q;
    const Eigen::Matrix2d S = sys.H * P * sys.H.transpose() + sys.R;
    const Matrix4x2 K = P * sys.H.transpose() * S.inverse();
    x += K * (y - sys.H * x);
    P -= K * S * K.transpose();

    ASSERT_EQ(ukf.Predict(f, sys.dt, sys.Q), Status::kOk);
    ASSERT_EQ(ukf.Update(h, y, sys.R), Status::kOk);
    ExpectNear(ukf.state(), x, kPrecision, "state step " + std::to_string(step));
    ExpectNear(ukf.covariance(), P, kPrecision, "covariance step " + std::to_string(step));
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, LinearEquivalenceTest,
                         ::testing::ValuesIn(testing::TestSchemes()), testing::SchemeTestName);

ConstantPositionMeasurement PaperMeasurement() {
  ConstantPositionMeasurement h;
  h.camera = {1774.6155, 0.12, 0.0};
  return h;
}

// Simon's points are Julier's with kappa = 0 minus the zero-weight centre.
TEST(UnscentedKalmanFilterTest, SimonEqualsJulierWithZeroKappa) {
  ConstantPositionFilter simon({SigmaScheme::kSimon, 1, 2, 0});
  ConstantPositionFilter julier({SigmaScheme::kJulier, 1, 2, 0});
  const Eigen::Vector2d x0(1.5, 0.02);
  const Eigen::Matrix2d P0 = Eigen::Vector2d(0.02, 0.001).asDiagonal();
  ASSERT_EQ(simon.Reset(x0, P0), Status::kOk);
  ASSERT_EQ(julier.Reset(x0, P0), Status::kOk);
  const auto h = PaperMeasurement();
  const Eigen::Matrix2d Q = 1e-6 * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d R = 0.1 * Eigen::Matrix2d::Identity();
  const double ys[][2] = {{140.0, 16.0}, {150.0, 19.0}, {146.0, 17.0}, {155.0, 18.5}};
  for (const auto& y : ys) {
    ASSERT_EQ(simon.Predict(ConstantPositionModel{}, 1.0, Q), Status::kOk);
    ASSERT_EQ(julier.Predict(ConstantPositionModel{}, 1.0, Q), Status::kOk);
    ASSERT_EQ(simon.Update(h, Eigen::Vector2d(y[0], y[1]), R), Status::kOk);
    ASSERT_EQ(julier.Update(h, Eigen::Vector2d(y[0], y[1]), R), Status::kOk);
    ExpectNear(simon.state(), julier.state(), 1e-12, "state");
    ExpectNear(simon.covariance(), julier.covariance(), 1e-12, "covariance");
  }
}

// One hand-checked nonlinear step: for a static state the prediction only adds
// Q, and the posterior must move Z toward f B / d of the measurement.
TEST(UnscentedKalmanFilterTest, PaperModelPullsTowardMeasurement) {
  ConstantPositionFilter ukf;
  ASSERT_EQ(ukf.Reset(Eigen::Vector2d(1.5, 0.0), 0.01 * Eigen::Matrix2d::Identity()), Status::kOk);
  ASSERT_EQ(ukf.Predict(ConstantPositionModel{}, 1.0, 1e-4 * Eigen::Matrix2d::Identity()),
            Status::kOk);
  EXPECT_NEAR(ukf.state()[0], 1.5, 1e-15);
  EXPECT_NEAR(ukf.covariance()(0, 0), 0.0101, 1e-15);
  const auto h = PaperMeasurement();
  const double fb = h.camera.focal_px * h.camera.baseline_m;
  ASSERT_EQ(ukf.Update(h, Eigen::Vector2d(fb / 1.4, 0.0), 0.1 * Eigen::Matrix2d::Identity()),
            Status::kOk);
  EXPECT_LT(ukf.state()[0], 1.41);
  EXPECT_GT(ukf.state()[0], 1.39);
  EXPECT_LT(ukf.covariance()(0, 0), 1e-4);
}

// Snapshot of the filter to check that a refused step changed nothing.
struct Snapshot {
  Eigen::Vector2d x;
  Eigen::Matrix2d P;
  explicit Snapshot(const ConstantPositionFilter& f) : x(f.state()), P(f.covariance()) {}
  bool operator==(const ConstantPositionFilter& f) const {
    return x == f.state() && P == f.covariance();
  }
};

class BadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(ukf_.Reset(Eigen::Vector2d(1.5, 0.02), Eigen::Vector2d(0.01, 0.001).asDiagonal()),
              Status::kOk);
  }
  ConstantPositionFilter ukf_;
  ConstantPositionMeasurement h_ = PaperMeasurement();
  Eigen::Matrix2d Q_ = 1e-6 * Eigen::Matrix2d::Identity();
  Eigen::Matrix2d R_ = 0.1 * Eigen::Matrix2d::Identity();
};

TEST_F(BadInputTest, NanAndInfiniteMeasurementsAreRefused) {
  const Snapshot before(ukf_);
  EXPECT_EQ(ukf_.Update(h_, Eigen::Vector2d(NAN, 17.5), R_), Status::kInvalidMeasurement);
  EXPECT_EQ(ukf_.Update(h_, Eigen::Vector2d(147.7, INFINITY), R_), Status::kInvalidMeasurement);
  EXPECT_EQ(ukf_.Update(h_, Eigen::Vector2d(-INFINITY, 17.5), R_), Status::kInvalidMeasurement);
  EXPECT_TRUE(before == ukf_);
  ConstantPositionFilter::MeasurementPrediction prediction;
  ASSERT_EQ(ukf_.PredictMeasurement(h_, R_, &prediction), Status::kOk);
  EXPECT_TRUE(std::isinf(prediction.MahalanobisSquared(Eigen::Vector2d(NAN, 0.0))));
  EXPECT_EQ(ukf_.Update(prediction, Eigen::Vector2d(NAN, 0.0)), Status::kInvalidMeasurement);
  EXPECT_TRUE(before == ukf_);
}

TEST_F(BadInputTest, InvalidTimeStepAndNoiseAreRefused) {
  const Snapshot before(ukf_);
  EXPECT_EQ(ukf_.Predict(ConstantPositionModel{}, -0.1, Q_), Status::kInvalidArgument);
  EXPECT_EQ(ukf_.Predict(ConstantPositionModel{}, NAN, Q_), Status::kInvalidArgument);
  Eigen::Matrix2d bad = Q_;
  bad(0, 1) = NAN;
  EXPECT_EQ(ukf_.Predict(ConstantPositionModel{}, 1.0, bad), Status::kInvalidArgument);
  EXPECT_EQ(ukf_.Update(h_, Eigen::Vector2d(147.7, 17.5), bad), Status::kInvalidArgument);
  EXPECT_TRUE(before == ukf_);
}

TEST_F(BadInputTest, SingularCovariancesAreRefused) {
  const Snapshot before(ukf_);
  EXPECT_EQ(ukf_.Reset(Eigen::Vector2d(1.0, 1.0), Eigen::Matrix2d::Zero()),
            Status::kNotPositiveDefinite);
  EXPECT_EQ(ukf_.Reset(Eigen::Vector2d(1.0, 1.0), Eigen::Matrix2d::Ones()),
            Status::kNotPositiveDefinite);
  EXPECT_EQ(ukf_.Reset(Eigen::Vector2d(NAN, 1.0), Eigen::Matrix2d::Identity()),
            Status::kInvalidArgument);
  EXPECT_TRUE(before == ukf_);
  // A model that ignores the state with R = 0 gives a singular S.
  const auto constant = [](const Eigen::Vector2d&, Eigen::Vector2d* y) {
    *y = Eigen::Vector2d(1.0, 2.0);
    return true;
  };
  EXPECT_EQ(ukf_.Update(constant, Eigen::Vector2d(1.0, 2.0), Eigen::Matrix2d::Zero()),
            Status::kNotPositiveDefinite);
  // Measuring the whole state exactly leaves a zero posterior covariance.
  const auto exact = [](const Eigen::Vector2d& x, Eigen::Vector2d* y) {
    *y = x;
    return true;
  };
  EXPECT_EQ(ukf_.Update(exact, Eigen::Vector2d(1.4, 0.0), Eigen::Matrix2d::Zero()),
            Status::kNotPositiveDefinite);
  EXPECT_TRUE(before == ukf_);
}

TEST_F(BadInputTest, SigmaPointBehindCameraIsRefusedWithoutNan) {
  // Z = 0.1 m with sigma_Z = 1 m: Simon's points reach Z = 0.1 - sqrt(2) < 0.
  ASSERT_EQ(ukf_.Reset(Eigen::Vector2d(0.1, 0.0), Eigen::Matrix2d::Identity()), Status::kOk);
  const Snapshot before(ukf_);
  EXPECT_EQ(ukf_.Update(h_, Eigen::Vector2d(147.7, 17.5), R_), Status::kOutsideModelDomain);
  EXPECT_TRUE(before == ukf_);
  EXPECT_TRUE(ukf_.state().allFinite());
  // Exactly at Z = 0 as well.
  ASSERT_EQ(ukf_.Reset(Eigen::Vector2d(0.0, 0.0), 1e-6 * Eigen::Matrix2d::Identity()), Status::kOk);
  EXPECT_EQ(ukf_.Update(h_, Eigen::Vector2d(147.7, 17.5), R_), Status::kOutsideModelDomain);
}

TEST_F(BadInputTest, NonFiniteModelOutputIsRefused) {
  const Snapshot before(ukf_);
  const auto nan_model = [](const Eigen::Vector2d& x, double) {
    return Eigen::Vector2d(x[0], NAN);
  };
  EXPECT_EQ(ukf_.Predict(nan_model, 1.0, Q_), Status::kNonFiniteResult);
  const auto inf_measurement = [](const Eigen::Vector2d&, Eigen::Vector2d* y) {
    *y = Eigen::Vector2d(INFINITY, 0.0);
    return true;
  };
  EXPECT_EQ(ukf_.Update(inf_measurement, Eigen::Vector2d(1.0, 1.0), R_), Status::kNonFiniteResult);
  EXPECT_TRUE(before == ukf_);
}

TEST(UnscentedKalmanFilterTest, StatusNames) {
  EXPECT_STREQ(ToString(Status::kOk), "ok");
  EXPECT_STREQ(ToString(Status::kOutsideModelDomain),
               "sigma point outside the measurement model's domain");
}

TEST(UnscentedKalmanFilterTest, PredictAndUpdateDoNotAllocate) {
  ConstantVelocityFilter ukf({SigmaScheme::kMerwe, 0.5, 2.0, 0.0});
  ASSERT_EQ(ukf.Reset(Eigen::Vector4d(0.5, 4.0, 0.1, -0.3), 0.1 * Eigen::Matrix4d::Identity()),
            Status::kOk);
  ConstantVelocityMeasurement h;
  h.camera = {486.0, 0.12, 319.5};
  const Eigen::Matrix4d Q = ConstantVelocityProcessNoise(0.066, 1.0, 1.0);
  const Eigen::Matrix2d R = Eigen::Vector2d(0.25, 1.0).asDiagonal();
  Status status = Status::kOk;
  long allocations = 0;
  {
    const xhmap::testing::CountAllocations counter;
    for (int i = 0; i < 10; ++i) {
      const Status p = ukf.Predict(ConstantVelocityModel{}, 0.066, Q);
      const Status u = ukf.Update(h, Eigen::Vector2d(14.6, 335.0), R);
      if (p != Status::kOk) status = p;
      if (u != Status::kOk) status = u;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(status, Status::kOk);
  EXPECT_EQ(allocations, 0);
}

// Two-sided 95% bounds of a chi-square variable with k degrees of freedom,
// Wilson-Hilferty approximation (accurate to < 0.1% for k >= 100).
double ChiSquareQuantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}
constexpr double kZ975 = 1.959964;

// Normalised estimation error squared of the filter's state against 'truth'.
template <typename Filter, typename State>
double Nees(const Filter& ukf, const State& truth) {
  const State e = truth - ukf.state();
  return e.dot(ukf.covariance().llt().solve(e));
}

// The average NEES per step of 'runs' runs of a 'dim'-state filter against
// its two-sided 95% chi-square bounds.
struct NeesBounds {
  double lo = 0.0;
  double hi = 0.0;
  int steps_inside = 0;
  double mean = 0.0;  // over all steps
};

NeesBounds CheckNeesBounds(const std::vector<double>& nees_sum, int runs, int dim) {
  NeesBounds b;
  b.lo = ChiSquareQuantile(double(dim) * runs, -kZ975) / runs;
  b.hi = ChiSquareQuantile(double(dim) * runs, kZ975) / runs;
  for (const double sum : nees_sum) {
    const double anees = sum / runs;
    b.mean += anees / nees_sum.size();
    if (anees >= b.lo && anees <= b.hi) ++b.steps_inside;
  }
  return b;
}

class ConsistencyTest : public ::testing::TestWithParam<SigmaPointOptions> {};

// Truth drawn from the filter's prior and propagated with the modelled
// process noise; measurements through the true stereo model with the
// modelled noise. The average NEES over runs must stay within its chi-square
// bounds at (nearly) every step.
TEST_P(ConsistencyTest, ConstantVelocityNeesWithinChiSquareBounds) {
  constexpr int kRuns = 100;
  constexpr int kSteps = 60;
  constexpr double kDt = 1.0 / 15.0;
  constexpr double kAccelStd = 0.2;
  ConstantVelocityMeasurement h;
  h.camera = {486.0, 0.12, 319.5};
  const Eigen::Matrix2d R = Eigen::Vector2d(0.3 * 0.3, 1.0).asDiagonal();
  const Eigen::Matrix4d Q = ConstantVelocityProcessNoise(kDt, kAccelStd, kAccelStd);
  const Eigen::Vector4d prior_mean(0.5, 6.0, 0.3, -0.3);
  const Eigen::Matrix4d prior_cov = Eigen::Vector4d(0.05, 0.1, 0.04, 0.04).asDiagonal();
  const Eigen::LLT<Eigen::Matrix4d> prior_llt(prior_cov);
  const Eigen::Matrix4d prior_root = prior_llt.matrixL();

  std::mt19937_64 rng(2024);
  std::normal_distribution<double> normal;
  std::vector<double> nees_sum(kSteps, 0.0);
  for (int run = 0; run < kRuns; ++run) {
    Eigen::Vector4d truth = prior_mean + prior_root * Eigen::Vector4d(normal(rng), normal(rng),
                                                                      normal(rng), normal(rng));
    ConstantVelocityFilter ukf(GetParam());
    ASSERT_EQ(ukf.Reset(prior_mean, prior_cov), Status::kOk);
    for (int k = 0; k < kSteps; ++k) {
      for (int axis = 0; axis < 2; ++axis) {
        const double a = kAccelStd * normal(rng);
        truth[axis] += kDt * truth[2 + axis] + 0.5 * a * kDt * kDt;
        truth[2 + axis] += a * kDt;
      }
      Eigen::Vector2d y;
      ASSERT_TRUE(h(truth, &y)) << truth.transpose();
      y += Eigen::Vector2d(0.3 * normal(rng), 1.0 * normal(rng));
      ASSERT_EQ(ukf.Predict(ConstantVelocityModel{}, kDt, Q), Status::kOk);
      ASSERT_EQ(ukf.Update(h, y, R), Status::kOk);
      nees_sum[k] += Nees(ukf, truth);
    }
  }
  const NeesBounds b = CheckNeesBounds(nees_sum, kRuns, 4);
  // 95% bounds: expect about 57 of 60 steps inside; demand 51.
  EXPECT_GE(b.steps_inside, 51) << "bounds [" << b.lo << ", " << b.hi << "], mean " << b.mean;
  EXPECT_NEAR(b.mean, 4.0, 0.4);
}

INSTANTIATE_TEST_SUITE_P(Schemes, ConsistencyTest,
                         ::testing::Values(SigmaPointOptions{SigmaScheme::kSimon, 1, 2, 0},
                                           SigmaPointOptions{SigmaScheme::kJulier, 1, 2, -1},
                                           SigmaPointOptions{SigmaScheme::kMerwe, 1.0, 2, 0}),
                         testing::SchemeTestName);

// The paper's 2-state model: a point near 1.5 m seen with 3 px disparity
// noise (2%) and 1 px column noise, filtered with measurement noise 'R'.
// With 'walk' the point moves by the filter's process noise each step. Adds
// each step's NEES of every run to 'nees_sum' (one entry per step).
void SimulatePaperPoint(int runs, const Eigen::Matrix2d& R, bool walk,
                        std::vector<double>& nees_sum) {
  auto h = PaperMeasurement();
  const double fb = h.camera.focal_px * h.camera.baseline_m;
  const Eigen::Vector2d prior_mean(1.5, 0.015);
  const Eigen::Matrix2d prior_cov = Eigen::Vector2d(0.03 * 0.03, 0.002 * 0.002).asDiagonal();
  const Eigen::Matrix2d Q = Eigen::Vector2d(1e-6, 1e-8).asDiagonal();
  std::mt19937_64 rng(99);
  std::normal_distribution<double> normal;
  for (int run = 0; run < runs; ++run) {
    Eigen::Vector2d truth = prior_mean + Eigen::Vector2d(0.03 * normal(rng), 0.002 * normal(rng));
    ConstantPositionFilter ukf;
    ASSERT_EQ(ukf.Reset(prior_mean, prior_cov), Status::kOk);
    for (double& step_sum : nees_sum) {
      if (walk) truth += Eigen::Vector2d(1e-3 * normal(rng), 1e-4 * normal(rng));
      const Eigen::Vector2d y(fb / truth[0] + 3.0 * normal(rng),
                              h.camera.focal_px * truth[1] / truth[0] + normal(rng));
      ASSERT_EQ(ukf.Predict(ConstantPositionModel{}, 1.0, Q), Status::kOk);
      ASSERT_EQ(ukf.Update(h, y, R), Status::kOk);
      step_sum += Nees(ukf, truth);
    }
  }
}

TEST(ConsistencyTest, ConstantPositionNeesWithinChiSquareBounds) {
  constexpr int kRuns = 200;
  std::vector<double> nees_sum(40, 0.0);
  ASSERT_NO_FATAL_FAILURE(
      SimulatePaperPoint(kRuns, Eigen::Vector2d(3.0 * 3.0, 1.0).asDiagonal(), true, nees_sum));
  const NeesBounds b = CheckNeesBounds(nees_sum, kRuns, 2);
  EXPECT_GE(b.steps_inside, 34) << "bounds [" << b.lo << ", " << b.hi << "]";
}

// A deliberately overconfident filter (R 100x too small) must fail the same
// check, so the check can fail.
TEST(ConsistencyTest, OverconfidentFilterFailsTheCheck) {
  constexpr int kRuns = 100;
  std::vector<double> nees_sum(20, 0.0);
  ASSERT_NO_FATAL_FAILURE(
      SimulatePaperPoint(kRuns, Eigen::Vector2d(0.09, 0.01).asDiagonal(), false, nees_sum));
  const NeesBounds b = CheckNeesBounds(nees_sum, kRuns, 2);
  EXPECT_GT(b.mean, 2.0 * b.hi);
}

}  // namespace
}  // namespace xhmap::ukf
