#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "services/obstacle/tracking/tracker.h"

namespace xhmap::tracking {
namespace {

constexpr double kDt = 1.0 / 15.0;

geometry::StereoIntrinsics TestCamera() { return {486.0, 0.12, 319.5}; }

TrackerOptions PaperOptions() {
  TrackerOptions o;
  o.motion_model = MotionModel::kConstantPosition;
  o.disparity_std_px = 0.3;
  o.column_std_px = 1.5;
  o.position_noise_std_m = 0.01;
  return o;
}

// A static obstacle at X = 0.4 m, Z = 3 m, detected with Gaussian noise.
struct StaticScene {
  double x_m = 0.4;
  double z_m = 3.0;
  std::mt19937_64 rng{7};
  std::normal_distribution<double> normal;
  Detection Next() {
    const auto c = TestCamera();
    return {c.focal_px * x_m / z_m + c.cx_px + 1.5 * normal(rng),
            c.focal_px * c.baseline_m / z_m + 0.3 * normal(rng), 0.4, 0.3, 100};
  }
  Eigen::Vector2d Base() const { return {z_m, -x_m}; }
};

TEST(ConstantPositionTrackerTest, StaticObstacleConverges) {
  Tracker tracker(PaperOptions());
  StaticScene scene;
  double first_error = 0.0;
  for (int k = 0; k < 150; ++k) {
    const FrameResult r = tracker.Step(k * kDt, TestCamera(), {scene.Next()});
    ASSERT_EQ(r.status, FrameStatus::kOk);
    ASSERT_EQ(r.filter_failures, 0);
    ASSERT_EQ(tracker.tracks().size(), 1u) << "frame " << k;
    if (k == 0) first_error = (tracker.tracks()[0].position_m - scene.Base()).norm();
  }
  const TrackedObstacle& t = tracker.tracks()[0];
  EXPECT_TRUE(t.confirmed);
  EXPECT_EQ(t.id, 1u);
  // A detection now and then falls outside the 99% gate.
  EXPECT_GE(t.detection_count, 145);
  const double error = (t.position_m - scene.Base()).norm();
  // One detection is off by about sigma_Z = Z^2 / (f B) 0.3 px = 0.046 m.
  EXPECT_LT(error, 0.03);
  EXPECT_LT(error, first_error + 1e-9);
  // The depth variance fell well below one detection's.
  ukf::StereoPoint p;
  const Eigen::Matrix2d R = Eigen::Vector2d(0.09, 2.25).asDiagonal();
  const auto c = TestCamera();
  ASSERT_TRUE(
      ukf::Triangulate(c, {c.focal_px * c.baseline_m / 3.0, 319.5 + 486.0 * 0.4 / 3.0}, R, &p));
  EXPECT_LT(t.position_covariance_m2(0, 0), 0.2 * p.covariance(0, 0));
  EXPECT_GT(t.position_covariance_m2(0, 0), 0.0);
}

TEST(ConstantPositionTrackerTest, VelocityIsZeroAndCertain) {
  Tracker tracker(PaperOptions());
  StaticScene scene;
  for (int k = 0; k < 10; ++k) tracker.Step(k * kDt, TestCamera(), {scene.Next()});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const TrackedObstacle& t = tracker.tracks()[0];
  EXPECT_EQ(t.velocity_mps, Eigen::Vector2d::Zero());
  EXPECT_EQ(t.velocity_covariance_m2ps2, Eigen::Matrix2d::Zero());
  // The position covariance is symmetric and positive definite, in base_link.
  EXPECT_DOUBLE_EQ(t.position_covariance_m2(0, 1), t.position_covariance_m2(1, 0));
  EXPECT_GT(t.position_covariance_m2.determinant(), 0.0);
}

// A moving obstacle: the constant-position track lags behind it, the
// constant-velocity one follows; the process noise sets how far it lags.
TEST(ConstantPositionTrackerTest, LagsBehindAMovingObstacleByItsProcessNoise) {
  const auto run = [](TrackerOptions o) {
    o.disparity_std_px = 0.3;
    o.column_std_px = 1.5;
    Tracker tracker(o);
    const auto c = TestCamera();
    double z = 0.0;
    for (int k = 0; k < 60; ++k) {
      z = 4.0 - 0.5 * k * kDt;  // approaches at 0.5 m/s
      const Detection d{c.cx_px, c.focal_px * c.baseline_m / z, 0.4, 0.3, 100};
      tracker.Step(k * kDt, c, {d});
    }
    EXPECT_EQ(tracker.tracks().size(), 1u);
    return tracker.tracks().empty() ? INFINITY : tracker.tracks()[0].position_m.x() - z;
  };
  TrackerOptions velocity;
  velocity.acceleration_std_mps2 = 0.1;
  TrackerOptions stiff = PaperOptions();
  stiff.position_noise_std_m = 0.05;
  TrackerOptions loose = PaperOptions();
  loose.position_noise_std_m = 0.5;
  const double lag_velocity = run(velocity);
  const double lag_stiff = run(stiff);
  const double lag_loose = run(loose);
  EXPECT_LT(std::abs(lag_velocity), 0.02);
  std::printf("lag: constant velocity %.4f m, position noise 0.05: %.4f m, 0.5: %.4f m\n",
              lag_velocity, lag_stiff, lag_loose);
  EXPECT_GT(lag_stiff, 0.02);
  EXPECT_GT(lag_loose, 0.0);
  EXPECT_LT(lag_loose, 0.5 * lag_stiff);
}

TEST(ConstantPositionTrackerTest, OptionsAreChecked) {
  TrackerOptions o = PaperOptions();
  o.position_noise_std_m = 0.0;
  EXPECT_THROW(Tracker{o}, std::invalid_argument);
  o.position_noise_std_m = 0.01;
  EXPECT_NO_THROW(Tracker{o});
  // Sigma points are checked for the model's 2 states: Julier needs
  // n + kappa > 0, which kappa = -3 breaks for 2 states but not for 4.
  o.sigma_points.scheme = ukf::SigmaScheme::kJulier;
  o.sigma_points.kappa = -3.0;
  EXPECT_THROW(Tracker{o}, std::invalid_argument);
  o.motion_model = MotionModel::kConstantVelocity;
  EXPECT_NO_THROW(Tracker{o});
}

}  // namespace
}  // namespace xhmap::tracking
