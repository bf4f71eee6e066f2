#include "services/tilt/core/tilt_options.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"
#include "services/common/mcap/mcap_writer.h"
#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"
#include "services/tilt/core/accel_tilt.h"
#include "services/tilt/core/source_factory.h"

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;
constexpr double kDeg = geometry::kRadPerDeg;

TiltOptions FromString(const std::string& yaml) {
  return CreateTiltOptions(config::Dictionary::LoadString(yaml, "tilt.yaml"));
}

// The ConfigError message reading 'yaml' gives, or "" if none.
std::string LoadError(const std::string& yaml) {
  return xhmap::testing::ErrorOf<config::ConfigError>([&] { FromString(yaml); });
}

TEST(TiltOptionsTest, ShippedFileLoads) {
  const TiltOptions o = LoadTiltOptionsFile(std::string(XHMAP_CONFIG_DIR) + "/tilt.yaml");
  EXPECT_NEAR(o.rate_hz, 50.0, kPrecision);
  EXPECT_EQ(o.source.kind, SourceKind::kSimulated);
  EXPECT_EQ(o.frame_id, "imu_link");
  EXPECT_EQ(o.base_frame, "base_link");
  EXPECT_TRUE(o.position_m.isApprox(Eigen::Vector3d(0.0, 0.0, 0.6), kPrecision));
  // The demo camera's mounting: level, pitched 0.1 rad nose down.
  EXPECT_NEAR(o.source.simulated.roll.amplitude_rad, 0.0, kPrecision);
  EXPECT_NEAR(o.source.simulated.roll.frequency_hz, 0.1, kPrecision);
  EXPECT_NEAR(o.source.simulated.pitch.offset_rad, 0.1, 1e-6);
  EXPECT_NEAR(o.source.simulated.noise_std_rad, 0.05 * kDeg, kPrecision);
  EXPECT_EQ(o.source.simulated.seed, 1u);
  EXPECT_TRUE(o.source.csv.loop);
  EXPECT_EQ(o.source.iio.device_path, "/sys/bus/iio/devices/iio:device0");
  EXPECT_TRUE(o.estimator.sensor_to_body.isIdentity(kPrecision));
  EXPECT_NEAR(o.estimator.filter.cutoff_hz, 2.0, kPrecision);
  EXPECT_NEAR(o.estimator.filter.min_std_rad, 0.05 * kDeg, kPrecision);
}

TEST(TiltOptionsTest, TiltSectionOrTopLevel) {
  const config::Dictionary root = config::Dictionary::LoadString(
      "tilt:\n  rate_hz: 20\n  source: csv\n  csv: {path: log.csv}\nother: 1\n");
  const TiltOptions o = CreateTiltOptions(root.GetDictionary("tilt"));
  EXPECT_NEAR(o.rate_hz, 20.0, kPrecision);
  EXPECT_EQ(o.source.kind, SourceKind::kCsv);
  EXPECT_EQ(o.source.csv.path, "log.csv");
  EXPECT_FALSE(o.source.csv.loop);
}

TEST(TiltOptionsTest, MinimalSimulatedUsesDefaults) {
  const TiltOptions o = FromString("rate_hz: 100\nsource: simulated\nsimulated: {}\n");
  EXPECT_NEAR(o.source.simulated.noise_std_rad, 0.0, kPrecision);
  EXPECT_NEAR(o.source.simulated.lag_s, 0.0, kPrecision);
  EXPECT_NEAR(o.estimator.filter.cutoff_hz, LowPassOptions{}.cutoff_hz, kPrecision);
  EXPECT_NEAR(o.estimator.max_accel_deviation_mps2, 0.0, kPrecision);
  EXPECT_EQ(o.frame_id, "imu_link");
}

TEST(TiltOptionsTest, FrameIdIsConfigurable) {
  EXPECT_EQ(
      FromString("rate_hz: 50\nsource: simulated\nsimulated: {}\nframe_id: robot1/imu\n").frame_id,
      "robot1/imu");
  EXPECT_EQ(LoadError("rate_hz: 50\nsource: simulated\nsimulated: {}\nframe_id: ''\n"),
            "tilt.yaml: frame_id: got '', expected a non-empty frame id");
  EXPECT_NE(LoadError("rate_hz: 50\nsource: simulated\nsimulated: {}\nframe_id: /imu_link\n")
                .find("tilt.yaml: frame_id: got '/imu_link', expected no leading '/'"),
            std::string::npos);
}

TEST(TiltOptionsTest, ImuPositionAndBaseFrame) {
  const std::string head = "rate_hz: 50\nsource: simulated\nsimulated: {}\n";
  TiltOptions o = FromString(head);
  EXPECT_EQ(o.base_frame, "base_link");
  EXPECT_TRUE(o.position_m.isZero());
  o = FromString(head + "base_frame: chassis\nmounting: {xyz_m: [0.1, -0.2, 100], yaw_deg: 90}\n");
  EXPECT_EQ(o.base_frame, "chassis");
  EXPECT_TRUE(o.position_m.isApprox(Eigen::Vector3d(0.1, -0.2, 100.0), kPrecision));
  EXPECT_FALSE(o.estimator.sensor_to_body.isIdentity(kPrecision));  // both keys read
  EXPECT_NE(LoadError(head + "mounting: {xyz_m: [0, 0]}\n").find("tilt.yaml: mounting.xyz_m: "),
            std::string::npos);
  EXPECT_EQ(LoadError(head + "mounting: {xyz_m: [0, 0, 100.001]}\n"),
            "tilt.yaml: mounting.xyz_m[2]: got 100.001, expected a number in [-100, 100]");
  EXPECT_EQ(LoadError(head + "base_frame: imu_link\n"),
            "tilt.yaml: base_frame: is 'imu_link', the frame_id itself");
  EXPECT_NE(LoadError(head + "base_frame: /base_link\n").find("tilt.yaml: base_frame: "),
            std::string::npos);
}

TEST(TiltOptionsTest, IioByName) {
  const TiltOptions o =
      FromString("rate_hz: 50\nsource: iio\niio:\n  name: lis3dh\n  devices_root: /tmp/fake\n");
  EXPECT_EQ(o.source.kind, SourceKind::kIio);
  EXPECT_EQ(o.source.iio.name, "lis3dh");
  EXPECT_EQ(o.source.iio.devices_root, "/tmp/fake");
  EXPECT_EQ(o.source.iio.device_path, "");
}

TEST(TiltOptionsTest, McapPlaysARecordedImuTopic) {
  xhmap::testing::TempDir dir("tilt_mcap");
  const std::string path = dir.File("run.mcap");
  {
    mcap::McapWriter w(path, mcap::McapWriterOptions{});
    const std::uint16_t schema = w.AddSchema("sensor_msgs/msg/Imu", "ros2msg", "");
    const std::uint8_t byte = 0;
    w.Write(w.AddChannel(schema, "/tilt/imu", "cdr"), 0, 1, 1, &byte, 1);
  }
  // rate_hz is optional: the recording has its own times.
  const TiltOptions o = FromString("source: mcap\nmcap: {path: " + path + ", loop: true}\n");
  EXPECT_EQ(o.source.kind, SourceKind::kMcap);
  EXPECT_STREQ(ToString(o.source.kind), "mcap");
  EXPECT_EQ(o.source.mcap.path, path);
  EXPECT_EQ(o.source.mcap.topic, "/tilt/imu");
  EXPECT_TRUE(o.source.mcap.loop);
  EXPECT_THROW(CreateTiltSource(o.source), TiltSourceError);
  // Stepping is the camera's.
  EXPECT_NE(LoadError("source: mcap\nmcap: {path: " + path + ", step: true}\n").find("step"),
            std::string::npos);
  EXPECT_NE(LoadError("source: mcap\nmcap: {path: " + path + ", topic: /imu}\n")
                .find("tilt.yaml: mcap.topic: '" + path + "' has no message on topic '/imu'"),
            std::string::npos);
}

TEST(TiltOptionsTest, MountingAngles) {
  const TiltOptions o = FromString(
      "rate_hz: 50\nsource: simulated\nsimulated: {}\n"
      "mounting: {roll_deg: 180, pitch_deg: 10, yaw_deg: -90}\n");
  const Eigen::Matrix3d expected =
      geometry::RotationFromRollPitchYaw(180 * kDeg, 10 * kDeg, -90 * kDeg);
  EXPECT_TRUE(o.estimator.sensor_to_body.isApprox(expected, kPrecision));
}

TEST(TiltOptionsTest, MountingMatrixIsOrthonormalised) {
  // Yaw 90 deg written with 4 digits of rounding noise.
  const TiltOptions o = FromString(
      "rate_hz: 50\nsource: simulated\nsimulated: {}\n"
      "mounting: {matrix: [0.0002, -1, 0,  1, 0, 0,  0, 0, 1]}\n");
  const Eigen::Matrix3d& m = o.estimator.sensor_to_body;
  EXPECT_NEAR((m.transpose() * m - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((m * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-3);
}

TEST(TiltOptionsTest, FilterKeys) {
  const TiltOptions o = FromString(
      "rate_hz: 50\nsource: simulated\nsimulated: {}\n"
      "filter: {cutoff_hz: 0, variance_time_constant_s: 5, initial_std_deg: 1, min_std_deg: 0.1, "
      "max_accel_deviation_mps2: 2.5}\n");
  EXPECT_NEAR(o.estimator.filter.cutoff_hz, 0.0, kPrecision);
  EXPECT_NEAR(o.estimator.filter.variance_time_constant_s, 5.0, kPrecision);
  EXPECT_NEAR(o.estimator.filter.initial_std_rad, 1.0 * kDeg, kPrecision);
  EXPECT_NEAR(o.estimator.filter.min_std_rad, 0.1 * kDeg, kPrecision);
  EXPECT_NEAR(o.estimator.max_accel_deviation_mps2, 2.5, kPrecision);
}

TEST(TiltOptionsTest, BadFilesNameTheKeyPath) {
  const std::string sim = "rate_hz: 50\nsource: simulated\nsimulated: {}\n";
  const struct {
    std::string yaml;
    std::string error;  // expected prefix of the message
  } kCases[] = {
      {"source: simulated\nsimulated: {}\n", "tilt.yaml: rate_hz: missing (required)"},
      {"rate_hz: 0\nsource: simulated\n",
       "tilt.yaml: rate_hz: got 0, expected a number in [0.1, 1000]"},
      {"rate_hz: fast\nsource: simulated\n", "tilt.yaml: rate_hz: got 'fast'"},
      {"rate_hz: 50\n", "tilt.yaml: source: missing (required)"},
      {"rate_hz: 50\nsource: gps\n",
       "tilt.yaml: source: got 'gps', expected one of: simulated, csv, iio, mcap"},
      {"rate_hz: 50\nsource: simulated\n", "tilt.yaml: simulated: missing (required)"},
      {"rate_hz: 50\nsource: csv\n", "tilt.yaml: csv: missing (required)"},
      {"rate_hz: 50\nsource: csv\ncsv: {loop: true}\n", "tilt.yaml: csv.path: missing (required)"},
      {"rate_hz: 50\nsource: csv\ncsv: {path: ''}\n", "tilt.yaml: csv.path: got ''"},
      {"rate_hz: 50\nsource: csv\ncsv: {path: a.csv, loop: often}\n",
       "tilt.yaml: csv.loop: got 'often', expected true or false"},
      {"rate_hz: 50\nsource: iio\niio: {}\n", "tilt.yaml: iio.device: give exactly one of"},
      {"rate_hz: 50\nsource: iio\niio: {device: /x, name: y}\n",
       "tilt.yaml: iio.name: give exactly one of"},
      {sim + "iio: {}\n", "tilt.yaml: iio.device: give exactly one of"},  // checked though unused
      {sim + "csv: {loop: true}\n", "tilt.yaml: csv.path: missing (required)"},
      {"rate_hz: 50\nsource: simulated\nsimulated: [1, 2]\n",
       "tilt.yaml: simulated: got a list, expected a mapping"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {noise_deg: abc}\n",
       "tilt.yaml: simulated.noise_deg: got 'abc'"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {noise_deg: -1}\n",
       "tilt.yaml: simulated.noise_deg: got -1, expected a number in [0, 30]"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {lag_s: -0.01}\n",
       "tilt.yaml: simulated.lag_s: got -0.01, expected a number in [0, 10]"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {seed: -3}\n",
       "tilt.yaml: simulated.seed: got -3, expected an integer >= 0"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {seed: 1.5}\n",
       "tilt.yaml: simulated.seed: got '1.5', expected an integer"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {roll: {amplitude_deg: -5}}\n",
       "tilt.yaml: simulated.roll.amplitude_deg: got -5"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {roll: {offset_deg: 200}}\n",
       "tilt.yaml: simulated.roll.offset_deg: got 200, expected a number in [-180, 180]"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {pitch: {offset_deg: 80, amplitude_deg: 20}}\n",
       "tilt.yaml: simulated.pitch.amplitude_deg: |offset_deg| + amplitude_deg must not exceed 89, "
       "got 80 and 20"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {pitch: {frequency_hz: -0.1}}\n",
       "tilt.yaml: simulated.pitch.frequency_hz: got -0.1"},
      {"rate_hz: 50\nsource: simulated\nsimulated: {pitch: {amplitud_deg: 2}}\n",
       "tilt.yaml: simulated.pitch.amplitud_deg: unknown key"},
      {sim + "mounting: {roll_deg: 0, matrix: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n",
       "tilt.yaml: mounting.matrix: give either 'matrix' or roll/pitch/yaw, not both"},
      {sim + "mounting: {matrix: [1, 0, 0, 0, 1, 0, 0, 0]}\n",
       "tilt.yaml: mounting.matrix: got 8 numbers, expected 9"},
      {sim + "mounting: {matrix: [2, 0, 0, 0, 1, 0, 0, 0, 1]}\n",
       "tilt.yaml: mounting.matrix[0]: got 2, expected a number in [-1, 1]"},
      {sim + "mounting: {matrix: [1, 0, 0, 0, 1, 0, 0, 0.5, 0.5]}\n",
       "tilt.yaml: mounting.matrix: is not a rotation"},
      {sim + "mounting: {matrix: [1, 0, 0, 0, 1, 0, 0, 0, -1]}\n",
       "tilt.yaml: mounting.matrix: is not a rotation"},  // a mirror
      {sim + "mounting: {pitch_deg: 95}\n",
       "tilt.yaml: mounting.pitch_deg: got 95, expected a number in [-90, 90]"},
      {sim + "mounting: {yaw: 90}\n", "tilt.yaml: mounting.yaw: unknown key"},
      {sim + "filter: {cutoff_hz: 25}\n",
       "tilt.yaml: filter.cutoff_hz: got 25, expected 0 (off) or below half of rate_hz (25)"},
      {sim + "filter: {cutoff_hz: -1}\n",
       "tilt.yaml: filter.cutoff_hz: got -1, expected a number in [0, 1000]"},
      {sim + "filter: {min_std_deg: 20}\n",
       "tilt.yaml: filter.min_std_deg: got 20, expected a number in [0, 10]"},
      {sim + "filter: {cutof_hz: 2}\n", "tilt.yaml: filter.cutof_hz: unknown key"},
      {"rate_hz: 3\nsource: simulated\nsimulated: {}\n",
       "tilt.yaml: filter: the default cut-off of 2 Hz needs rate_hz above 4"},
      {sim + "rate: 50\n", "tilt.yaml: rate: unknown key"},
  };
  for (const auto& c : kCases) {
    const std::string error = LoadError(c.yaml);
    EXPECT_EQ(error.rfind(c.error, 0), 0u) << "yaml:\n" << c.yaml << "\nerror: " << error;
  }
}

TEST(TiltOptionsTest, MissingFileIsAConfigError) {
  EXPECT_THROW(LoadTiltOptionsFile("/nonexistent/tilt.yaml"), config::ConfigError);
}

}  // namespace
}  // namespace xhmap::tilt
