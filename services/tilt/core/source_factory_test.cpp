#include "services/tilt/core/source_factory.h"

#include <gtest/gtest.h>

#include "services/common/testing/temp_dir.h"

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;

TEST(SourceFactoryTest, BuildsTheChosenSource) {
  SourceOptions o;
  o.kind = SourceKind::kSimulated;
  o.simulated.roll.offset_rad = 0.1;
  auto simulated = CreateTiltSource(o);
  ASSERT_NE(dynamic_cast<SimulatedTiltSource*>(simulated.get()), nullptr);
  EXPECT_NEAR(simulated->Next(0.0)->roll_rad, 0.1, kPrecision);

  const xhmap::testing::TempDir dir("tilt_factory");
  o.kind = SourceKind::kCsv;
  o.csv.path = dir.Write("log.csv", "t,roll,pitch\n0,0.2,0\n");
  auto csv = CreateTiltSource(o);
  ASSERT_NE(dynamic_cast<CsvTiltSource*>(csv.get()), nullptr);
  EXPECT_NEAR(csv->Next(5.0)->roll_rad, 0.2, kPrecision);
  EXPECT_TRUE(csv->Finished());

  o.kind = SourceKind::kIio;
  dir.Write("iio:device0/in_accel_x_raw", "0\n");
  dir.Write("iio:device0/in_accel_y_raw", "0\n");
  dir.Write("iio:device0/in_accel_z_raw", "100\n");
  dir.Write("iio:device0/in_accel_scale", "0.1\n");
  o.iio.device_path = (dir.path() / "iio:device0").string();
  auto iio = CreateTiltSource(o);
  ASSERT_NE(dynamic_cast<IioTiltSource*>(iio.get()), nullptr);
  EXPECT_NEAR(iio->Next(0.0)->accel_mps2.z(), 10.0, kPrecision);
}

TEST(SourceFactoryTest, OpeningErrorsPropagate) {
  SourceOptions o;
  o.kind = SourceKind::kCsv;
  o.csv.path = "/nonexistent/log.csv";
  EXPECT_THROW(CreateTiltSource(o), TiltSourceError);
  o.kind = SourceKind::kIio;
  o.iio.device_path = "/nonexistent/iio:device0";
  EXPECT_THROW(CreateTiltSource(o), TiltSourceError);
}

TEST(SourceFactoryTest, KindNames) {
  EXPECT_STREQ(ToString(SourceKind::kSimulated), "simulated");
  EXPECT_STREQ(ToString(SourceKind::kCsv), "csv");
  EXPECT_STREQ(ToString(SourceKind::kIio), "iio");
}

}  // namespace
}  // namespace xhmap::tilt
