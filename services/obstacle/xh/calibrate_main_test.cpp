// Runs the xhmap-calibrate program on disparity files written here.

#include <sys/wait.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "services/common/disparity_io/disparity_io.h"
#include "services/obstacle/xh/xh_options.h"

namespace xhmap::xh {
namespace {

constexpr double kHeight = 0.6;
constexpr double kPitch = 0.1;

std::string Dir() { return ::testing::TempDir(); }

// Exit status of a shell command.
int ExitStatus(const std::string& command) {
  const int status = std::system((command + " > " + Dir() + "/xh_calibrate_out.txt 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A flat floor seen by the demo camera, with disparity noise.
cv::Mat FloorFrame(std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat f(480, 640, CV_32FC1);
  for (int v = 0; v < 480; ++v) {
    const double s = 0.12 * ((v - 239.5) * std::cos(kPitch) + 486.0 * std::sin(kPitch));
    for (int u = 0; u < 640; ++u) {
      const double d = s > 0.0 ? s / kHeight + rng.gaussian(0.3) : 0.0;
      f.at<float>(v, u) = static_cast<float>(std::max(0.0, d));
    }
  }
  return f;
}

std::string Cli() { return XHMAP_CALIBRATE_CLI; }

TEST(CalibrateMainTest, WritesACalibrationTheOptionsLoad) {
  std::string files;
  for (int i = 0; i < 3; ++i) {
    const std::string path = Dir() + "/xh_floor_" + std::to_string(i) + ".pfm";
    io::WriteDisparity(path, FloorFrame(i + 1));
    files += " " + path;
  }
  const std::string out = Dir() + "/xh_cli_calibration.yaml";
  std::remove(out.c_str());
  ASSERT_EQ(ExitStatus(Cli() +
                       " --focal 486 --baseline 0.12 --min-disparity 9 --max-disparity 48"
                       " --pitch 0.1 --output " +
                       out + files),
            0);
  const FloorCalibration c = LoadFloorCalibration(out);
  EXPECT_EQ(c.frames, 3);
  EXPECT_NEAR(c.pitch_rad, kPitch, 1e-12);
  EXPECT_NEAR(c.geometry.cx_px, 319.5, 1e-12);  // image centre by default
  const double increment = kHeight / (0.12 * std::cos(kPitch));
  EXPECT_NEAR(c.band.increment_rows_per_px, increment, 0.01 * increment);
  EXPECT_NEAR(FloorRow(c.band, 9.0), 239.5 - 486.0 * std::tan(kPitch) + 9.0 * increment, 0.5);
}

TEST(CalibrateMainTest, RefusesFramesWithoutFloor) {
  const std::string wall = Dir() + "/xh_wall.pfm";
  io::WriteDisparity(wall, cv::Mat(480, 640, CV_32FC1, cv::Scalar(20.0f)));
  const std::string out = Dir() + "/xh_cli_wall.yaml";
  std::remove(out.c_str());
  EXPECT_EQ(ExitStatus(Cli() + " --focal 486 --baseline 0.12 --output " + out + " " + wall), 1);
  EXPECT_FALSE(std::ifstream(out).good());  // nothing written
}

TEST(CalibrateMainTest, BadArgumentsExitWith2) {
  EXPECT_EQ(ExitStatus(Cli() + " --baseline 0.12 --output x.yaml some.pfm"), 2);  // no focal length
  EXPECT_EQ(ExitStatus(Cli() + " --focal abc --baseline 0.12 --output x.yaml some.pfm"), 2);
  EXPECT_EQ(ExitStatus(Cli() + " --focal 486 --baseline 0.12 --output x.yaml"), 2);  // no input
  EXPECT_EQ(ExitStatus(Cli() + " --focal 486 --baseline 0.12 --output x.yaml --bogus a.pfm"), 2);
  EXPECT_EQ(ExitStatus(Cli() + " --focal 486 --baseline 0.12 --output x.yaml /nonexistent.pfm"), 2);
  EXPECT_EQ(ExitStatus(Cli() + " --help"), 0);
}

}  // namespace
}  // namespace xhmap::xh
