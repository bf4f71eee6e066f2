#include "services/tilt/core/tilt_estimator.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"
#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;
using geometry::kPi;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = kStandardGravity_mps2;

TiltEstimatorOptions Unfiltered(const Eigen::Matrix3d& sensor_to_body) {
  TiltEstimatorOptions o;
  o.sensor_to_body = sensor_to_body;
  o.filter.cutoff_hz = 0.0;
  return o;
}

TiltSample AccelSample(double stamp_s, const Eigen::Vector3d& accel) {
  TiltSample s;
  s.stamp_s = stamp_s;
  s.accel_mps2 = accel;
  s.has_accel = true;
  return s;
}

TiltSample AngleSample(double stamp_s, double roll_rad, double pitch_rad) {
  TiltSample s;
  s.stamp_s = stamp_s;
  s.roll_rad = roll_rad;
  s.pitch_rad = pitch_rad;
  return s;
}

// What a sensor mounted with 'sensor_to_body' reads when the body has the
// given roll and pitch.
Eigen::Vector3d SensorReading(const Eigen::Matrix3d& sensor_to_body, double roll_rad,
                              double pitch_rad) {
  return sensor_to_body.transpose() * AccelFromRollPitch(roll_rad, pitch_rad);
}

TEST(TiltEstimatorTest, IdentityMountingKeepsAngles) {
  TiltEstimator e(Unfiltered(Eigen::Matrix3d::Identity()));
  TiltSample out;
  ASSERT_EQ(e.Update(AccelSample(1.0, AccelFromRollPitch(0.1, -0.2)), &out), SampleStatus::kOk);
  EXPECT_NEAR(out.roll_rad, 0.1, kPrecision);
  EXPECT_NEAR(out.pitch_rad, -0.2, kPrecision);
  EXPECT_NEAR(out.stamp_s, 1.0, kPrecision);
  EXPECT_TRUE(out.has_accel);
  EXPECT_NEAR((out.accel_mps2 - AccelFromRollPitch(0.1, -0.2)).norm(), 0.0, kPrecision);
}

TEST(TiltEstimatorTest, SensorPitchedOnLevelBody) {
  // Sensor nose-down by 10 deg on a level body: it reads pitch +10 deg, the
  // body is level.
  const Eigen::Matrix3d m = geometry::RotationFromRollPitchYaw(0.0, 10.0 * kDeg, 0.0);
  const Eigen::Vector3d reading = SensorReading(m, 0.0, 0.0);
  geometry::RollPitch sensor;
  ASSERT_EQ(RollPitchFromAccel(reading, &sensor), SampleStatus::kOk);
  EXPECT_NEAR(sensor.pitch_rad, 10.0 * kDeg, kPrecision);

  TiltEstimator e(Unfiltered(m));
  TiltSample out;
  ASSERT_EQ(e.Update(AccelSample(0.0, reading), &out), SampleStatus::kOk);
  EXPECT_NEAR(out.roll_rad, 0.0, kPrecision);
  EXPECT_NEAR(out.pitch_rad, 0.0, kPrecision);
  EXPECT_NEAR((out.accel_mps2 - Eigen::Vector3d(0, 0, kG)).norm(), 0.0, 1e-12 * kG);
}

// Rates pass unfiltered into the body: unchanged with the identity
// mounting; with the sensor yawed 90 degrees the sensor's pitch rate is
// the body's roll rate, with the opposite sign. Without rates, none.
TEST(TiltEstimatorTest, RatesAreCarriedIntoTheBody) {
  TiltSample raw = AngleSample(0.0, 3.0 * kDeg, 5.0 * kDeg);
  raw.roll_rate_radps = 0.4;
  raw.pitch_rate_radps = -0.1;
  raw.has_rates = true;
  TiltEstimator identity(Unfiltered(Eigen::Matrix3d::Identity()));
  TiltSample out;
  ASSERT_EQ(identity.Update(raw, &out), SampleStatus::kOk);
  ASSERT_TRUE(out.has_rates);
  EXPECT_NEAR(out.roll_rate_radps, 0.4, 1e-6);
  EXPECT_NEAR(out.pitch_rate_radps, -0.1, 1e-6);

  const Eigen::Matrix3d m = geometry::RotationFromRollPitchYaw(0.0, 0.0, 90.0 * kDeg);
  TiltSample level = AngleSample(0.0, 0.0, 0.0);
  level.pitch_rate_radps = 0.3;
  level.has_rates = true;
  TiltEstimator yawed(Unfiltered(m));
  ASSERT_EQ(yawed.Update(level, &out), SampleStatus::kOk);
  ASSERT_TRUE(out.has_rates);
  EXPECT_NEAR(out.roll_rate_radps, -0.3, 1e-6);
  EXPECT_NEAR(out.pitch_rate_radps, 0.0, 1e-6);

  raw.has_rates = false;
  ASSERT_EQ(identity.Update(raw, &out), SampleStatus::kOk);
  EXPECT_FALSE(out.has_rates);
}

TEST(TiltEstimatorTest, SensorYawedNinetyDegreesSwapsAxes) {
  // Sensor x along body y (left): the body's roll shows up as the sensor's
  // nose going up, i.e. negative sensor pitch.
  const Eigen::Matrix3d m = geometry::RotationFromRollPitchYaw(0.0, 0.0, 90.0 * kDeg);
  const Eigen::Vector3d reading = SensorReading(m, 12.0 * kDeg, 0.0);
  geometry::RollPitch sensor;
  ASSERT_EQ(RollPitchFromAccel(reading, &sensor), SampleStatus::kOk);
  EXPECT_NEAR(sensor.pitch_rad, -12.0 * kDeg, kPrecision);
  EXPECT_NEAR(sensor.roll_rad, 0.0, kPrecision);

  TiltEstimator e(Unfiltered(m));
  TiltSample out;
  ASSERT_EQ(e.Update(AccelSample(0.0, reading), &out), SampleStatus::kOk);
  EXPECT_NEAR(out.roll_rad, 12.0 * kDeg, kPrecision);
  EXPECT_NEAR(out.pitch_rad, 0.0, kPrecision);
}

TEST(TiltEstimatorTest, UpsideDownMountingWithTilt) {
  const Eigen::Matrix3d m = geometry::RotationFromRollPitchYaw(kPi, 0.0, 0.0);
  TiltEstimator e(Unfiltered(m));
  TiltSample out;
  ASSERT_EQ(e.Update(AccelSample(0.0, SensorReading(m, -0.3, 0.25)), &out), SampleStatus::kOk);
  EXPECT_NEAR(out.roll_rad, -0.3, kPrecision);
  EXPECT_NEAR(out.pitch_rad, 0.25, kPrecision);
}

TEST(TiltEstimatorTest, AngleSamplesAreRotatedLikeAccel) {
  const Eigen::Matrix3d m = geometry::RotationFromRollPitchYaw(0.1, -0.2, 0.7);
  const Eigen::Vector3d reading = SensorReading(m, 0.05, 0.15);
  geometry::RollPitch sensor;
  ASSERT_EQ(RollPitchFromAccel(reading, &sensor), SampleStatus::kOk);
  TiltEstimator e(Unfiltered(m));
  TiltSample out;
  ASSERT_EQ(e.Update(AngleSample(0.0, sensor.roll_rad, sensor.pitch_rad), &out), SampleStatus::kOk);
  EXPECT_NEAR(out.roll_rad, 0.05, kPrecision);
  EXPECT_NEAR(out.pitch_rad, 0.15, kPrecision);
  EXPECT_FALSE(out.has_accel);
}

TEST(TiltEstimatorTest, FiltersBodyAngles) {
  TiltEstimatorOptions o;
  o.filter.cutoff_hz = 1.0;
  TiltEstimator e(o);
  TiltSample out;
  ASSERT_EQ(e.Update(AngleSample(0.0, 0.0, 0.0), &out), SampleStatus::kOk);
  const double tau_s = 1.0 / (2.0 * kPi);
  ASSERT_EQ(e.Update(AngleSample(tau_s, 0.2, -0.1), &out), SampleStatus::kOk);
  EXPECT_NEAR(out.roll_rad, 0.2 * (1.0 - std::exp(-1.0)), kPrecision);
  EXPECT_NEAR(out.pitch_rad, -0.1 * (1.0 - std::exp(-1.0)), kPrecision);
  EXPECT_GT(out.roll_var_rad2, 0.0);
  EXPECT_GT(out.pitch_var_rad2, 0.0);
}

TEST(TiltEstimatorTest, AccelFarFromGravityIsRefusedWhenGated) {
  TiltEstimatorOptions o = Unfiltered(Eigen::Matrix3d::Identity());
  o.max_accel_deviation_mps2 = 1.0;
  TiltEstimator e(o);
  TiltSample out;
  out.roll_rad = 42.0;
  EXPECT_EQ(e.Update(AccelSample(0.0, {0.0, 0.0, kG + 1.5}), &out), SampleStatus::kAccelOutOfRange);
  EXPECT_EQ(e.Update(AccelSample(0.0, {0.0, 0.0, kG - 1.5}), &out), SampleStatus::kAccelOutOfRange);
  EXPECT_EQ(out.roll_rad, 42.0);  // untouched
  EXPECT_EQ(e.Update(AccelSample(0.0, {0.0, 0.0, kG + 0.9}), &out), SampleStatus::kOk);
  // Without the gate the same reading passes.
  TiltEstimator open(Unfiltered(Eigen::Matrix3d::Identity()));
  EXPECT_EQ(open.Update(AccelSample(0.0, {0.0, 0.0, kG + 1.5}), &out), SampleStatus::kOk);
}

TEST(TiltEstimatorTest, BadSamplesAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TiltEstimator e(Unfiltered(Eigen::Matrix3d::Identity()));
  TiltSample out;
  EXPECT_EQ(e.Update(AccelSample(nan, {0, 0, kG}), &out), SampleStatus::kNonFinite);
  EXPECT_EQ(e.Update(AccelSample(0.0, {0, nan, kG}), &out), SampleStatus::kNonFinite);
  EXPECT_EQ(e.Update(AccelSample(0.0, {0, 0, 0}), &out), SampleStatus::kDegenerate);
  EXPECT_EQ(e.Update(AngleSample(0.0, nan, 0.0), &out), SampleStatus::kNonFinite);
  // A refused sample does not disturb the filter state.
  TiltEstimatorOptions o;
  o.filter.cutoff_hz = 1.0;
  TiltEstimator f(o);
  ASSERT_EQ(f.Update(AngleSample(0.0, 0.1, 0.0), &out), SampleStatus::kOk);
  EXPECT_EQ(f.Update(AccelSample(0.5, {0, 0, 0}), &out), SampleStatus::kDegenerate);
  ASSERT_EQ(f.Update(AngleSample(1.0, 0.1, 0.0), &out), SampleStatus::kOk);
  EXPECT_NEAR(out.roll_rad, 0.1, kPrecision);
}

TEST(TiltEstimatorTest, StatusNames) {
  EXPECT_STREQ(ToString(SampleStatus::kOk), "ok");
  EXPECT_STREQ(ToString(SampleStatus::kAccelOutOfRange),
               "acceleration magnitude too far from gravity");
}

}  // namespace
}  // namespace xhmap::tilt
