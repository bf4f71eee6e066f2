#include "services/obstacle/xh/stage_pictures.h"

#include <cmath>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/obstacle/xh/demo_camera_testing.h"
#include "services/obstacle/xh/pipeline.h"

namespace xhmap::xh {
namespace {

using pictures::RenderOccupancyGrid;
using pictures::RenderXhMap;
using pictures::WritePng;

// Floor with one block 2.4 m ahead, right of the axis.
cv::Mat Frame() { return DemoBlockFrame(CV_32FC1, 0.0); }

// Where the pictures go: XHMAP_PICTURES_DIR when set (to look at them),
// else the test's temporary folder.
std::string PictureDir() {
  const char* dir = std::getenv("XHMAP_PICTURES_DIR");
  return dir ? std::string(dir) : ::testing::TempDir();
}

class PicturesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    options_.camera_height_m = 0.6;
    options_.calibration.band = DemoFloorBand();
    options_.calibration.pitch_rad = 0.1;
    options_.reference_stages = true;  // keeps the images for the overlay
  }
  PipelineOptions options_;
};

TEST_F(PicturesTest, GridShowsRobotObstacleAndFreeSpace) {
  Pipeline p(options_);
  const PipelineResult& r = p.Process(Frame(), DemoGeometry(), geometry::RollPitch{0.0, 0.1});
  ASSERT_EQ(r.detections.size(), 1u);
  const int cell = 6;
  const cv::Mat image = RenderOccupancyGrid(r.grid, DetectionMarks(r.detections), cell);
  ASSERT_EQ(image.type(), CV_8UC3);
  // Layout: 56 px left margin, 34 top; x up, y to the left.
  const int left = 56, top = 34;
  EXPECT_EQ(image.cols, left + 80 * cell + 24);
  EXPECT_EQ(image.rows, top + 80 * cell + 64);
  auto pixel = [&](double x, double y) {
    const double px = left + (4.0 - y) / 0.1 * cell;
    const double py = top + (8.0 - x) / 0.1 * cell;
    return image.at<cv::Vec3b>(static_cast<int>(py), static_cast<int>(px));
  };
  // The robot marker just ahead of the origin is red.
  const cv::Vec3b robot = pixel(0.05, 0.0);
  EXPECT_GT(robot[2], 150);
  EXPECT_LT(robot[0], 80);
  // Free floor straight ahead is white; beside the field of view grey.
  EXPECT_EQ(pixel(1.75, 0.15), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(pixel(0.55, 3.65), cv::Vec3b(150, 150, 150));
  // The obstacle's cell is dark or orange, not white or grey.
  int col = 0, row = 0;
  ASSERT_TRUE(r.grid.CellOf(r.detections[0].x_m, r.detections[0].y_m, col, row));
  const double cx = r.grid.origin_x_m + (col + 0.5) * 0.1;
  const double cy = r.grid.origin_y_m + (row + 0.5) * 0.1;
  const cv::Vec3b o = pixel(cx, cy);
  EXPECT_LT(o[0], 100);

  const std::string path = PictureDir() + "/xh_grid.png";
  WritePng(path, image);
  EXPECT_EQ(cv::imread(path).size(), image.size());
}

TEST_F(PicturesTest, XhMapAndOverlay) {
  Pipeline p(options_);
  const cv::Mat frame = Frame();
  const PipelineResult& r = p.Process(frame, DemoGeometry(), geometry::RollPitch{0.0, 0.1});
  const cv::Mat xh = RenderXhMap(r.xh_map, 18);
  EXPECT_EQ(xh.cols, 64 + 20 * 18 + 90);
  EXPECT_EQ(xh.rows, 34 + 32 * 18 + 44);
  // The block's cell (band 13, d = 24 -> bin 15) is bright.
  const cv::Vec3b hot = xh.at<cv::Vec3b>(34 + 15 * 18 + 9, 64 + 13 * 18 + 9);
  EXPECT_GT(hot[0] + hot[1] + hot[2], 300);
  WritePng(PictureDir() + "/xh_map.png", xh);

  // The overlay needs the reference stage's images: run it directly.
  ReferenceXhStage stage;
  const XhStageParams params =
      p.StageParams(frame.size(), DemoGeometry(), geometry::RollPitch{0.0, 0.1});
  XhMap map;
  XhStageStats stats;
  stage.Run(frame, params, map, stats);
  const cv::Mat overlay = RenderFloorOverlay(stage, params, 45.0);
  EXPECT_EQ(overlay.cols, 660);
  // A floor pixel below the block is magenta; the block keeps its colour.
  EXPECT_EQ(overlay.at<cv::Vec3b>(34 + 420, 10 + 100), cv::Vec3b(200, 60, 200));
  EXPECT_NE(overlay.at<cv::Vec3b>(34 + 250, 10 + 440), cv::Vec3b(200, 60, 200));
  WritePng(PictureDir() + "/xh_floor_overlay.png", overlay);
  EXPECT_THROW(WritePng("/nonexistent-dir/x.png", overlay), std::runtime_error);
}

TEST_F(PicturesTest, VDisparityShowsTheFit) {
  CalibrationOptions o;
  o.min_disparity_px = 9.0;
  o.max_disparity_px = 48.0;
  FloorCalibrator c(o);
  c.AddFrame(Frame());
  const CalibrationResult r = c.Finish(DemoGeometry(), geometry::RollPitch{0.0, 0.1});
  ASSERT_EQ(r.status, CalibrationStatus::kOk) << r.message;
  const cv::Mat image = RenderVDisparity(c.vdisparity(), r, 6);
  EXPECT_EQ(image.rows, 34 + 480 + 44);
  WritePng(PictureDir() + "/xh_vdisparity.png", image);
}

}  // namespace
}  // namespace xhmap::xh
