// Runs the built xhmap-detect on disparity files written here (the demo
// camera's floor with one block), on bad inputs, and on shared/data when it
// is there.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/common/disparity_io/disparity_io.h"
#include "services/common/grid/cell_values.h"
#include "services/common/testing/run_program.h"
#include "services/common/testing/temp_dir.h"
#include "services/obstacle/xh/demo_camera_testing.h"
#include "services/obstacle/xh/xh_options.h"

namespace xhmap::obstacle {
namespace {

namespace fs = std::filesystem;

const std::string kDetect = XHMAP_DETECT_BINARY;
const std::string kCalibrate = XHMAP_CALIBRATE_BINARY;
const std::string kDemoConfig = std::string(XHMAP_CONFIG_DIR) + "/obstacle.yaml";

// One row of obstacles.csv.
struct Row {
  int frame = 0;
  std::string kind;
  double x_m = 0.0;
  double y_m = 0.0;
  bool has_covariance = false;
};

std::vector<Row> ReadRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,kind,id,x_m,y_m,width_m,depth_m,cov_xx_m2,cov_xy_m2,cov_yy_m2");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (line.back() == ',') fields.emplace_back();
    EXPECT_EQ(fields.size(), 10u) << line;
    if (fields.size() != 10u) continue;
    Row r;
    r.frame = std::stoi(fields[0]);
    r.kind = fields[1];
    r.x_m = std::stod(fields[3]);
    r.y_m = std::stod(fields[4]);
    r.has_covariance = !fields[7].empty();
    rows.push_back(r);
  }
  return rows;
}

// Expects the three pictures of each of 'frames' frames, readable.
void ExpectPictures(const std::string& dir, int frames) {
  for (int i = 0; i < frames; ++i) {
    char stem[32];
    std::snprintf(stem, sizeof(stem), "/frame_%06d_", i);
    for (const char* kind : {"grid", "xhmap", "floor"}) {
      const std::string path = dir + stem + kind + ".png";
      EXPECT_FALSE(cv::imread(path).empty()) << path;
    }
    // The demo configuration's grid: 80 x 80 cells.
    const cv::Mat cells = cv::imread(dir + stem + "cells.pgm", cv::IMREAD_UNCHANGED);
    EXPECT_EQ(cells.type(), CV_8UC1);
    EXPECT_EQ(cells.size(), cv::Size(80, 80));
  }
  char next[32];
  std::snprintf(next, sizeof(next), "/frame_%06d_grid.png", frames);
  EXPECT_FALSE(fs::exists(dir + next));
}

class DetectMainTest : public ::testing::Test {
 protected:
  DetectMainTest() : dir_("detect_main") {}

  // Writes the demo block frame as a PFM and as a KITTI 16-bit PNG in turn.
  std::vector<std::string> WriteBlockFrames(int count) {
    std::vector<std::string> paths;
    for (int i = 0; i < count; ++i) {
      const std::string path =
          dir_.File("frames/block_" + std::to_string(i) + (i % 2 == 0 ? ".pfm" : ".png"));
      fs::create_directories(dir_.File("frames"));
      io::WriteDisparity(path, xh::DemoBlockFrame(CV_32FC1, 0.3));
      paths.push_back(path);
    }
    return paths;
  }

  std::string DemoRun(const std::string& more) const {
    return "--config " + kDemoConfig + " --focal 486 --baseline 0.12 " + more;
  }

  testing::TempDir dir_;
};

TEST_F(DetectMainTest, BlockFramesGiveFilesAndRowsAtTheBlock) {
  WriteBlockFrames(5);
  const std::string out = dir_.File("out");
  // The folder is read in natural order: block_0 .. block_4.
  const testing::ProgramRun run = testing::RunProgram(
      kDetect, DemoRun("--summary --output " + out + " " + dir_.File("frames")));
  ASSERT_EQ(run.status, 0) << run.err;
  ExpectPictures(out, 5);
  // The block: 2.4 m ahead along the optical axis at d = 24.3 px, centre
  // column 439.5, i.e. 0.59 m right of the axis.
  const double x = 486.0 * 0.12 / 24.3;
  const double y = -(439.5 - 319.5) * x / 486.0;
  int detections = 0, tracks = 0;
  for (const Row& r : ReadRows(out + "/obstacles.csv")) {
    SCOPED_TRACE(r.kind + " in frame " + std::to_string(r.frame));
    EXPECT_NEAR(r.x_m, x, 0.25);
    EXPECT_NEAR(r.y_m, y, 0.15);
    EXPECT_EQ(r.has_covariance, r.kind == "track");
    detections += r.kind == "detection";
    tracks += r.kind == "track";
  }
  EXPECT_EQ(detections, 5);
  // The grid cell under the block's centre is occupied, its mirror image
  // left of the axis (bare floor) free: cells of 0.1 m from (0, -4) m.
  const cv::Mat cells = cv::imread(out + "/frame_000000_cells.pgm", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(cells.empty());
  const double ground_x = x / std::cos(0.1) - 0.5 * 0.6 * std::tan(0.1);
  const int col = static_cast<int>(ground_x / 0.1);
  EXPECT_GE(cells.at<std::uint8_t>(static_cast<int>((y + 4.0) / 0.1), col),
            grid::kOccupancyObstacleMin);
  EXPECT_EQ(cells.at<std::uint8_t>(static_cast<int>((-y + 4.0) / 0.1), col), grid::kOccupancyFree);
  // Confirmed after 3 hits: frames 2, 3 and 4.
  EXPECT_EQ(tracks, 3);
  EXPECT_NE(run.out.find("frames: 5\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("frames with obstacles: 5\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("obstacles: 5\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("tracks born: 1\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("ms per frame: "), std::string::npos) << run.out;
  // Not a terminal: one progress line every 10 frames and at the end.
  EXPECT_NE(run.err.find("5/5 frames\n"), std::string::npos) << run.err;
}

TEST_F(DetectMainTest, JsonLinesWithTheSameObstacles) {
  const std::vector<std::string> frames = WriteBlockFrames(1);
  const std::string out = dir_.File("json");
  const testing::ProgramRun run =
      testing::RunProgram(kDetect, DemoRun("--format json --output " + out + " " + frames[0]));
  ASSERT_EQ(run.status, 0) << run.err;
  std::ifstream in(out + "/obstacles.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.rfind("{\"frame\":0,\"kind\":\"detection\",\"id\":1,\"x_m\":", 0), 0u) << line;
  EXPECT_NE(line.find("\"covariance_m2\":null}"), std::string::npos) << line;
  EXPECT_FALSE(std::getline(in, line));
  EXPECT_TRUE(run.out.empty()) << run.out;  // no --summary
}

TEST_F(DetectMainTest, BadInputsExit2NamingTheFile) {
  const std::string out = dir_.File("bad");
  const std::string missing = dir_.File("missing.pfm");
  testing::ProgramRun run =
      testing::RunProgram(kDetect, DemoRun("--output " + out + " " + missing));
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(missing), std::string::npos) << run.err;

  const std::string corrupt = dir_.Write("corrupt.png", "this is not a PNG file");
  run = testing::RunProgram(kDetect, DemoRun("--output " + out + " " + corrupt));
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(corrupt), std::string::npos) << run.err;

  // A good frame first: the bad one is found when it is read.
  const std::vector<std::string> good = WriteBlockFrames(1);
  run = testing::RunProgram(kDetect, DemoRun("--output " + out + " " + good[0] + " " + corrupt));
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(corrupt), std::string::npos) << run.err;

  // A recording that is not MCAP: no camera options needed, the file named.
  const std::string not_mcap = dir_.Write("run.mcap", "not an MCAP recording at all");
  run =
      testing::RunProgram(kDetect, "--config " + kDemoConfig + " --output " + out + " " + not_mcap);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(not_mcap), std::string::npos) << run.err;

  const std::string unknown = dir_.Write("frame.bmp", "BM");
  run = testing::RunProgram(kDetect, DemoRun("--output " + out + " " + unknown));
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(unknown), std::string::npos) << run.err;

  run = testing::RunProgram(kDetect, DemoRun("--output '' " + good[0]));
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--output"), std::string::npos) << run.err;

  const std::string bad_config = dir_.Write("bad.yaml", "obstacle: {frame_id: base_link}\n");
  run = testing::RunProgram(
      kDetect,
      "--config " + bad_config + " --focal 486 --baseline 0.12 --output " + out + " " + good[0]);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("pipeline_file"), std::string::npos) << run.err;
}

TEST_F(DetectMainTest, UnwritableOutputExits3) {
  const std::string file = dir_.Write("plain_file", "x");
  const std::vector<std::string> frames = WriteBlockFrames(1);
  const testing::ProgramRun run =
      testing::RunProgram(kDetect, DemoRun("--output " + file + "/out " + frames[0]));
  EXPECT_EQ(run.status, 3);
  EXPECT_NE(run.err.find(file), std::string::npos) << run.err;
}

}  // namespace
}  // namespace xhmap::obstacle
