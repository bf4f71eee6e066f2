#include "services/obstacle/tracking/tracker_options.h"

#include <gtest/gtest.h>

#include "services/common/testing/error_of.h"

namespace xhmap::tracking {
namespace {

constexpr double kPrecision = 1e-12;

std::string LoadError(const std::string& yaml) {
  return xhmap::testing::ErrorOf<config::ConfigError>([&] {
    const auto d = config::Dictionary::LoadString(yaml, "obstacle.yaml");

    CreateTrackerOptions(d.GetDictionary("tracking"));

    d.CheckAllKeysUsed();
  });
}

TEST(TrackerOptionsTest, EmptySectionKeepsDefaults) {
  const auto d = config::Dictionary::LoadString("{}");
  const TrackerOptions o = CreateTrackerOptions(d);
  const TrackerOptions defaults;
  EXPECT_EQ(o.sigma_points.scheme, defaults.sigma_points.scheme);
  EXPECT_EQ(o.gate_chi2, defaults.gate_chi2);
  EXPECT_EQ(o.confirm_hits, defaults.confirm_hits);
  EXPECT_EQ(o.max_tracks, defaults.max_tracks);
}

TEST(TrackerOptionsTest, ReadsEveryKey) {
  const auto d = config::Dictionary::LoadString(
      "sigma_points: {scheme: merwe, alpha: 0.5, beta: 2, kappa: 0}\n"
      "disparity_std_px: 0.3\ncolumn_std_px: 1.5\nacceleration_std_mps2: 0.4\n"
      "coasting_acceleration_std_mps2: 0.05\n"
      "initial_velocity_std_mps: 2\ngate_chi2: 13.8\nconfirm_hits: 2\nconfirm_window: 4\n"
      "max_misses: 7\nmax_coasting_misses: 9\nsize_smoothing: 0.5\nmin_pixel_fraction: 0.4\n"
      "min_depth_m: 0.2\nmax_tracks: "
      "10\n"
      "max_detections: 20\n");
  const TrackerOptions o = CreateTrackerOptions(d);
  EXPECT_NO_THROW(d.CheckAllKeysUsed());
  EXPECT_EQ(o.sigma_points.scheme, ukf::SigmaScheme::kMerwe);
  EXPECT_NEAR(o.sigma_points.alpha, 0.5, kPrecision);
  EXPECT_NEAR(o.disparity_std_px, 0.3, kPrecision);
  EXPECT_NEAR(o.column_std_px, 1.5, kPrecision);
  EXPECT_NEAR(o.acceleration_std_mps2, 0.4, kPrecision);
  EXPECT_NEAR(o.coasting_acceleration_std_mps2, 0.05, kPrecision);
  EXPECT_NEAR(o.initial_velocity_std_mps, 2.0, kPrecision);
  EXPECT_NEAR(o.gate_chi2, 13.8, kPrecision);
  EXPECT_EQ(o.confirm_hits, 2);
  EXPECT_EQ(o.confirm_window, 4);
  EXPECT_EQ(o.max_misses, 7);
  EXPECT_EQ(o.max_coasting_misses, 9);
  EXPECT_NEAR(o.size_smoothing, 0.5, kPrecision);
  EXPECT_NEAR(o.min_pixel_fraction, 0.4, kPrecision);
  EXPECT_NEAR(o.min_depth_m, 0.2, kPrecision);
  EXPECT_EQ(o.max_tracks, 10);
  EXPECT_EQ(o.max_detections, 20);
}

TEST(TrackerOptionsTest, ErrorsNameTheKey) {
  EXPECT_NE(LoadError("tracking: {confirm_hits: 6, confirm_window: 5}\n")
                .find("tracking.confirm_hits: got 6, expected at most confirm_window = 5"),
            std::string::npos);
  EXPECT_NE(LoadError("tracking: {gate_chi2: -1}\n").find("tracking.gate_chi2"), std::string::npos);
  EXPECT_NE(LoadError("tracking: {min_pixel_fraction: 0.95}\n").find("tracking.min_pixel_fraction"),
            std::string::npos);
  EXPECT_NE(LoadError("tracking: {sigma_points: {scheme: unscented}}\n")
                .find("tracking.sigma_points.scheme"),
            std::string::npos);
  EXPECT_NE(LoadError("tracking: {sigma_points: {scheme: julier, kappa: -5}}\n")
                .find("julier needs n + kappa > 0"),
            std::string::npos);
  EXPECT_NE(LoadError("tracking: {gate_chi: 9}\n").find("tracking.gate_chi: unknown key"),
            std::string::npos);
  EXPECT_NE(LoadError("tracking: {coasting_acceleration_std_mps2: 0}\n")
                .find("tracking.coasting_acceleration_std_mps2"),
            std::string::npos);
  EXPECT_EQ(LoadError("tracking: {coasting_acceleration_std_mps2: 100}\n"), "");
  EXPECT_NE(LoadError("tracking: {coasting_acceleration_std_mps2: 100.001}\n")
                .find("tracking.coasting_acceleration_std_mps2"),
            std::string::npos);
  EXPECT_EQ(LoadError("tracking: {max_misses: 3}\n"), "");
  EXPECT_EQ(LoadError("tracking: {max_misses: 7, max_coasting_misses: 7}\n"), "");
  EXPECT_NE(LoadError("tracking: {max_misses: 7, max_coasting_misses: 6}\n")
                .find("tracking.max_coasting_misses: got 6, expected at least max_misses = 7"),
            std::string::npos);
}

TEST(TrackerOptionsTest, MotionModel) {
  const TrackerOptions defaults;
  EXPECT_EQ(defaults.motion_model, MotionModel::kConstantVelocity);
  EXPECT_EQ(CreateTrackerOptions(config::Dictionary::LoadString("{}")).motion_model,
            MotionModel::kConstantVelocity);
  const TrackerOptions paper = CreateTrackerOptions(config::Dictionary::LoadString(
      "motion_model: constant_position\nposition_noise_std_m: 0.02\n"));
  EXPECT_EQ(paper.motion_model, MotionModel::kConstantPosition);
  EXPECT_NEAR(paper.position_noise_std_m, 0.02, kPrecision);
  EXPECT_EQ(CreateTrackerOptions(config::Dictionary::LoadString("motion_model: constant_velocity"))
                .motion_model,
            MotionModel::kConstantVelocity);
  EXPECT_NE(LoadError("tracking: {motion_model: constant_acceleration}\n")
                .find("tracking.motion_model: got 'constant_acceleration', expected one of: "
                      "constant_velocity, constant_position"),
            std::string::npos);
  EXPECT_NE(
      LoadError("tracking: {position_noise_std_m: 0}\n").find("tracking.position_noise_std_m"),
      std::string::npos);
  // Sigma points are checked against the chosen model's state count.
  EXPECT_EQ(LoadError("tracking: {sigma_points: {scheme: julier, kappa: -3}}\n"), "");
  EXPECT_NE(LoadError("tracking: {motion_model: constant_position,"
                      " sigma_points: {scheme: julier, kappa: -3}}\n")
                .find("tracking.sigma_points.kappa"),
            std::string::npos);
}

// Without the key, coasting lasts at least as long as a plain miss.
TEST(TrackerOptionsTest, CoastingFollowsALargerMissLimit) {
  const TrackerOptions defaults;
  EXPECT_EQ(
      CreateTrackerOptions(config::Dictionary::LoadString("max_misses: 3\n")).max_coasting_misses,
      defaults.max_coasting_misses);
  EXPECT_EQ(
      CreateTrackerOptions(config::Dictionary::LoadString("max_misses: 80\n")).max_coasting_misses,
      80);
}

}  // namespace
}  // namespace xhmap::tracking
