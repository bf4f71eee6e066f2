// xhmap-match and xhmap-evaluate with the shipped KITTI preset on the four
// KITTI 2012 frames of shared/data/kitti (skips when they are not there):
// the grid of the matched disparity scored against the LiDAR points, and
// the programs' errors for missing inputs.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/common/testing/run_program.h"
#include "services/common/testing/temp_dir.h"

namespace {

using xhmap::testing::ProgramRun;
using xhmap::testing::RunProgram;

const char* const kFrames[] = {"000003", "000010", "000040", "000100"};

std::string DataDir() {
  const char* source = std::getenv("XHMAP_SOURCE_DIR");
  return source ? std::string(source) + "/../shared/data/kitti" : std::string();
}

std::string Preset(const std::string& file) {
  return std::string(XHMAP_CONFIG_DIR) + "/kitti/" + file;
}

struct Score {
  double precision = -1.0;
  double recall = -1.0;
};

// The "<frame> <grid> 0-20 m ..." lines of xhmap-evaluate, by frame and grid.
std::map<std::string, Score> WithinTwentyMetres(const std::string& out) {
  std::map<std::string, Score> scores;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    char frame[64], grid[16];
    Score s;
    if (std::sscanf(line.c_str(), "%63s %15s 0-20 m precision %lf (%*d/%*d) recall %lf", frame,
                    grid, &s.precision, &s.recall) == 4) {
      scores[std::string(frame) + " " + grid] = s;
    }
  }
  return scores;
}

class KittiEvaluationTest : public ::testing::Test {
 protected:
  KittiEvaluationTest() : dir_("kitti_evaluation") {}

  // Matches every pair and evaluates it; false when the data is not there.
  bool Run() {
    if (DataDir().empty() || !std::filesystem::is_directory(DataDir())) return false;
    std::string pairs, disparities;
    for (const char* f : kFrames) {
      const std::string stem = DataDir() + "/" + f + "_10_";
      pairs += " " + stem + "left.png " + stem + "right.png";
      disparities += " " + dir_.File(std::string(f) + "_10.pfm") + " " + stem + "disp_noc.png";
    }
    const ProgramRun match =
        RunProgram(XHMAP_MATCH_BINARY,
                   "--config " + Preset("camera.yaml") + " --output " + dir_.File("") + pairs);
    EXPECT_EQ(match.status, 0) << match.err;
    run_ = RunProgram(XHMAP_EVALUATE_BINARY, "--pipeline " + Preset("pipeline.yaml") +
                                                 " --evaluation " + Preset("evaluation.yaml") +
                                                 " --output " + dir_.File("") + disparities);
    std::fputs(run_.out.c_str(), stdout);
    return true;
  }

  xhmap::testing::TempDir dir_;
  ProgramRun run_;
};

TEST_F(KittiEvaluationTest, MatchedGridAgainstLidarWithinTwentyMetres) {
  if (!Run()) GTEST_SKIP() << "no KITTI frames under " << DataDir();
  ASSERT_EQ(run_.status, 0) << run_.err;
  const std::map<std::string, Score> scores = WithinTwentyMetres(run_.out);
  for (const char* f : kFrames) {
    SCOPED_TRACE(f);
    const std::string frame = std::string(f) + "_10";
    ASSERT_EQ(scores.count(frame + " matched"), 1u) << run_.out;
    ASSERT_EQ(scores.count(frame + " lidar"), 1u) << run_.out;
    const Score& s = scores.at(frame + " matched");
    EXPECT_GE(s.precision, 0.90);
    // 000100 (a field with thin posts, verges 0.3-0.4 m above the road)
    // meets it only with the preset's pooled evidence (16 of its 20
    // reference cells; 11 without).
    EXPECT_GE(s.recall, 0.80);
    const cv::Mat overlay = cv::imread(dir_.File(frame + "_overlay.png"));
    EXPECT_EQ(overlay.size(), cv::Size(50 * 4, 55 * 4));
  }
}

TEST(KittiEvaluationErrorsTest, MissingInputsExitTwoNamingTheFile) {
  xhmap::testing::TempDir dir("kitti_evaluation_errors");
  const std::string missing = dir.File("none.pfm");
  ProgramRun run = RunProgram(XHMAP_EVALUATE_BINARY,
                              "--pipeline " + Preset("pipeline.yaml") + " --evaluation " +
                                  Preset("evaluation.yaml") + " " + missing + " " + missing);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(missing), std::string::npos) << run.err;

  const std::string bad_config = dir.Write("evaluation.yaml", "camera: {focal_px: 1}\n");
  run = RunProgram(XHMAP_EVALUATE_BINARY, "--pipeline " + Preset("pipeline.yaml") +
                                              " --evaluation " + bad_config + " a.pfm b.png");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("camera.baseline_m"), std::string::npos) << run.err;

  const std::string not_image = dir.Write("left.png", "not a picture");
  run = RunProgram(XHMAP_MATCH_BINARY, "--config " + Preset("camera.yaml") + " --output " +
                                           dir.File("out") + " " + not_image + " " + not_image);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(not_image), std::string::npos) << run.err;

  run = RunProgram(XHMAP_MATCH_BINARY,
                   "--config " + dir.File("none.yaml") + " " + not_image + " " + not_image);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(dir.File("none.yaml")), std::string::npos) << run.err;
}

}  // namespace
