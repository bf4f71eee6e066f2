// Runs the xhmap-calibrate program on disparity files written here.

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "services/common/disparity_io/disparity_io.h"
#include "services/obstacle/xh/xh_options.h"

namespace xhmap::xh {
namespace {

constexpr double kHeight = 0.6;
constexpr double kPitch = 0.1;

std::string Dir() { return ::testing::TempDir(); }

// What the last ExitStatus command wrote to stdout and stderr.
std::string last_output;

// Exit status of a shell command.
int ExitStatus(const std::string& command) {
  // Unique per process: ctest runs the test cases in parallel.
  const std::string output = Dir() + "/xh_calibrate_out_" + std::to_string(::getpid()) + ".txt";
  const int status = std::system((command + " > " + output + " 2>&1").c_str());
  std::ostringstream text;
  text << std::ifstream(output).rdbuf();
  last_output = text.str();
  std::remove(output.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool OutputHas(const std::string& part) { return last_output.find(part) != std::string::npos; }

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

TEST(CalibrateMainTest, SizeCapIsAnOption) {
  const std::string floor = Dir() + "/xh_cap_floor.pfm";  // 640 x 480
  io::WriteDisparity(floor, FloorFrame(7));
  const std::string out = Dir() + "/xh_cli_cap_" + std::to_string(::getpid()) + ".yaml";
  const std::string cli = Cli() +
                          " --focal 486 --baseline 0.12 --min-disparity 9 --max-disparity 48"
                          " --pitch 0.1 --quiet --output " +
                          out;
  // One pixel short on either side, then exactly the size.
  EXPECT_EQ(ExitStatus(cli + " --max-width 639 " + floor), 2);
  EXPECT_TRUE(OutputHas(floor) && OutputHas("640x480") && OutputHas("639x8192")) << last_output;
  EXPECT_EQ(ExitStatus(cli + " --max-height 479 " + floor), 2);
  EXPECT_TRUE(OutputHas(floor) && OutputHas("640x480") && OutputHas("8192x479")) << last_output;
  EXPECT_EQ(ExitStatus(cli + " --max-width 640 --max-height 480 " + floor), 0) << last_output;
  EXPECT_EQ(ExitStatus(cli + " --max-width 16384 --max-height 16384 " + floor), 0) << last_output;

  // The default cap is 8192 x 8192: one column or row more is refused until
  // the cap is raised (the file is then read; it shows no floor).
  const std::string wide = Dir() + "/xh_cap_wide.pfm";
  const std::string tall = Dir() + "/xh_cap_tall.pfm";
  io::WriteDisparity(wide, cv::Mat(1, 8193, CV_32FC1, cv::Scalar(20.0f)));
  io::WriteDisparity(tall, cv::Mat(8193, 1, CV_32FC1, cv::Scalar(20.0f)));
  EXPECT_EQ(ExitStatus(cli + " " + wide), 2);
  EXPECT_TRUE(OutputHas(wide) && OutputHas("8193x1") && OutputHas("8192x8192")) << last_output;
  EXPECT_EQ(ExitStatus(cli + " --max-width 8193 " + wide), 1) << last_output;
  EXPECT_TRUE(OutputHas("show no floor")) << last_output;
  EXPECT_EQ(ExitStatus(cli + " " + tall), 2);
  EXPECT_TRUE(OutputHas(tall) && OutputHas("1x8193") && OutputHas("8192x8192")) << last_output;
  EXPECT_EQ(ExitStatus(cli + " --max-height 8193 " + tall), 1) << last_output;
  std::remove(out.c_str());
}

TEST(CalibrateMainTest, SizeCapMustBeAnIntegerFrom1To16384) {
  const std::string cli = Cli() + " --focal 486 --baseline 0.12 --output x.yaml ";
  for (const char* flag : {"--max-width", "--max-height"}) {
    for (const char* value : {"0", "-1", "16385", "1.5", "abc", "''", "8192x", "99999999999"}) {
      EXPECT_EQ(ExitStatus(cli + flag + " " + value + " some.pfm"), 2) << flag << " " << value;
      EXPECT_TRUE(OutputHas(std::string(flag) + ": expected an integer from 1 to 16384"))
          << last_output;
    }
    EXPECT_EQ(ExitStatus(cli + flag), 2);  // no value
  }
  EXPECT_EQ(ExitStatus(Cli() + " --help"), 0);
  EXPECT_TRUE(OutputHas("--max-width N") && OutputHas("--max-height N")) << last_output;
}

}  // namespace
}  // namespace xhmap::xh
