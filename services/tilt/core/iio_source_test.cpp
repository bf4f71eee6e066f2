#include "services/tilt/core/iio_source.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"
#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;
constexpr double kScale = 0.0095768;  // [m/s^2 per count], an LSM6 at +-2 g

// A fake /sys/bus/iio/devices with one accelerometer, iio:device1.
class IioSourceTest : public ::testing::Test {
 protected:
  IioSourceTest() : root_("tilt_iio") {
    root_.Write("iio:device0/name", "some-adc\n");
    root_.Write("iio:device0/in_voltage0_raw", "17\n");
    Device("name", "lsm6dsl_accel\n");
    Device("in_accel_x_raw", "-177\n");  // about 1.7 m/s^2 toward the tail
    Device("in_accel_y_raw", "0\n");
    Device("in_accel_z_raw", "1009\n");
    Device("in_accel_scale", "0.0095768\n");
  }

  std::string Device(const std::string& file, const std::string& content) {
    return root_.Write("iio:device1/" + file, content);
  }
  std::string DevicePath() const { return (root_.path() / "iio:device1").string(); }
  IioSourceOptions Options() const {
    IioSourceOptions o;
    o.device_path = DevicePath();
    return o;
  }
  // The TiltSourceError message building a source gives, or "" if none.
  std::string SourceError(const IioSourceOptions& o) {
    return xhmap::testing::ErrorOf<TiltSourceError>([&] { IioTiltSource source(o); });
  }

  xhmap::testing::TempDir root_;
};

TEST_F(IioSourceTest, ReadsScaledAccel) {
  IioTiltSource source(Options());
  EXPECT_EQ(source.device_path(), DevicePath());
  const auto s = source.Next(3.5);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->stamp_s, 3.5, kPrecision);
  EXPECT_TRUE(s->has_accel);
  EXPECT_NEAR(s->accel_mps2.x(), -177 * kScale, kPrecision);
  EXPECT_NEAR(s->accel_mps2.y(), 0.0, kPrecision);
  EXPECT_NEAR(s->accel_mps2.z(), 1009 * kScale, kPrecision);
  EXPECT_NEAR(s->pitch_rad, std::atan2(177.0, 1009.0), kPrecision);  // nose down
  EXPECT_NEAR(s->roll_rad, 0.0, kPrecision);
}

TEST_F(IioSourceTest, RereadsRawValues) {
  IioTiltSource source(Options());
  Device("in_accel_y_raw", "500\n");
  const auto s = source.Next(0.0);
  EXPECT_NEAR(s->accel_mps2.y(), 500 * kScale, kPrecision);
  EXPECT_GT(s->roll_rad, 0.0);  // +y reading: left side up
}

TEST_F(IioSourceTest, PerAxisScaleAndOffsetsWin) {
  Device("in_accel_z_scale", "0.01\n");
  Device("in_accel_offset", "3\n");
  Device("in_accel_x_offset", "-2\n");
  IioTiltSource source(Options());
  EXPECT_NEAR(source.scale().x(), kScale, kPrecision);
  EXPECT_NEAR(source.scale().z(), 0.01, kPrecision);
  EXPECT_NEAR(source.offset().x(), -2.0, kPrecision);
  EXPECT_NEAR(source.offset().y(), 3.0, kPrecision);
  const Eigen::Vector3d a = source.ReadAccel();
  EXPECT_NEAR(a.x(), (-177 - 2) * kScale, kPrecision);
  EXPECT_NEAR(a.y(), (0 + 3) * kScale, kPrecision);
  EXPECT_NEAR(a.z(), (1009 + 3) * 0.01, kPrecision);
}

TEST_F(IioSourceTest, FindsDeviceByName) {
  IioSourceOptions o;
  o.devices_root = root_.path().string();
  o.name = "lsm6dsl_accel";
  EXPECT_EQ(FindIioDevice(o.devices_root, o.name), DevicePath());
  IioTiltSource source(o);
  EXPECT_EQ(source.device_path(), DevicePath());

  o.name = "bmi160";
  EXPECT_EQ(SourceError(o), root_.path().string() +
                                ": no IIO device named 'bmi160' (found: lsm6dsl_accel, some-adc)");
  root_.Write("iio:device7/name", "lsm6dsl_accel");
  o.name = "lsm6dsl_accel";
  EXPECT_NE(SourceError(o).find("2 IIO devices are named 'lsm6dsl_accel'"), std::string::npos);
  o.devices_root = (root_.path() / "absent").string();
  EXPECT_NE(SourceError(o).find("absent: no such folder"), std::string::npos);
}

TEST_F(IioSourceTest, MissingDeviceFolder) {
  IioSourceOptions o;
  o.device_path = (root_.path() / "iio:device9").string();
  EXPECT_EQ(SourceError(o), o.device_path + ": no such IIO device folder");
}

TEST_F(IioSourceTest, MissingRawFile) {
  std::filesystem::remove(root_.path() / "iio:device1/in_accel_y_raw");
  EXPECT_EQ(SourceError(Options()), DevicePath() + "/in_accel_y_raw: missing (no such file)");
}

TEST_F(IioSourceTest, MissingScale) {
  std::filesystem::remove(root_.path() / "iio:device1/in_accel_scale");
  Device("in_accel_x_scale", "0.01");  // x alone is not enough
  EXPECT_EQ(SourceError(Options()), DevicePath() +
                                        ": neither in_accel_y_scale nor in_accel_scale exists (the "
                                        "scale to m/s^2 is required)");
}

TEST_F(IioSourceTest, GarbageContent) {
  Device("in_accel_z_raw", "12a\n");
  EXPECT_EQ(SourceError(Options()),
            DevicePath() + "/in_accel_z_raw: expected an integer, got '12a'");
  Device("in_accel_z_raw", "\n");
  EXPECT_EQ(SourceError(Options()), DevicePath() + "/in_accel_z_raw: expected an integer, got ''");
  Device("in_accel_z_raw", "1.5\n");
  EXPECT_EQ(SourceError(Options()),
            DevicePath() + "/in_accel_z_raw: expected an integer, got '1.5'");
  Device("in_accel_z_raw", "1000\n");
  Device("in_accel_scale", "fast\n");
  EXPECT_EQ(SourceError(Options()),
            DevicePath() + "/in_accel_scale: expected a number, got 'fast'");
  Device("in_accel_scale", "-0.01\n");
  EXPECT_EQ(SourceError(Options()),
            DevicePath() + "/in_accel_scale: the scale must be positive, got -0.01");
  Device("in_accel_scale", "0.01\n");
  Device("in_accel_offset", "x\n");
  EXPECT_EQ(SourceError(Options()), DevicePath() + "/in_accel_offset: expected a number, got 'x'");
}

TEST_F(IioSourceTest, FolderInsteadOfFile) {
  std::filesystem::remove(root_.path() / "iio:device1/in_accel_x_raw");
  std::filesystem::create_directory(root_.path() / "iio:device1/in_accel_x_raw");
  EXPECT_EQ(SourceError(Options()),
            DevicePath() + "/in_accel_x_raw: is a folder, expected a sysfs attribute file");
}

TEST_F(IioSourceTest, FileVanishingLaterThrowsFromNext) {
  IioTiltSource source(Options());
  std::filesystem::remove(root_.path() / "iio:device1/in_accel_x_raw");
  EXPECT_THROW(source.Next(1.0), TiltSourceError);
  Device("in_accel_x_raw", "0\n");
  EXPECT_NO_THROW(source.Next(2.0));
}

}  // namespace
}  // namespace xhmap::tilt
