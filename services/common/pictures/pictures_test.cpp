#include "services/common/pictures/pictures.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "services/common/grid/cell_values.h"

namespace xhmap::pictures {
namespace {

// Where the pictures go: XHMAP_PICTURES_DIR when set (to look at them),
// else the test's temporary folder.
std::string PictureDir() {
  const char* dir = std::getenv("XHMAP_PICTURES_DIR");
  return dir ? std::string(dir) : ::testing::TempDir();
}

grid::OccupancyGrid UnknownGrid() {
  grid::OccupancyGrid grid;
  grid.resolution_m = 0.1;
  grid.width = 80;
  grid.height = 80;
  grid.origin_y_m = -4.0;
  grid.data.assign(80 * 80, grid::kOccupancyUnknown);
  return grid;
}

// Screen pixel of the middle of cell (col, row) with 'cell' px cells.
cv::Vec3b CellPixel(const cv::Mat& image, const grid::OccupancyGrid& g, int col, int row,
                    int cell) {
  const int left = 56, top = 34;
  return image.at<cv::Vec3b>(top + (g.width - 1 - col) * cell + cell / 2,
                             left + (g.height - 1 - row) * cell + cell / 2);
}

TEST(PicturesTest, GridShowsTracksInGreen) {
  const grid::OccupancyGrid grid = UnknownGrid();
  TrackMark t;
  t.id = 12;
  t.x_m = 4.25;  // off the metre lines
  t.y_m = 1.25;
  t.vy_mps = -0.5;
  t.width_m = 0.6;
  const int cell = 6, left = 56, top = 34;
  const cv::Mat with = RenderOccupancyGrid(grid, {}, cell, {t});
  const cv::Mat without = RenderOccupancyGrid(grid, {}, cell);
  // The circle's edge 0.3 m beside the track is green, and grey without it.
  const int px = static_cast<int>(left + (4.0 - (t.y_m + 0.3)) / 0.1 * cell);
  const int py = static_cast<int>(top + (8.0 - t.x_m) / 0.1 * cell);
  int green = 0;
  for (int dx = -2; dx <= 2; ++dx) {
    const cv::Vec3b v = with.at<cv::Vec3b>(py, px + dx);
    green += v[1] > 120 && v[0] < 100 && v[2] < 100;
  }
  EXPECT_GT(green, 0);
  EXPECT_EQ(without.at<cv::Vec3b>(py, px), cv::Vec3b(150, 150, 150));
  // The arrow points where it will be in 1 s (0.5 m to the right).
  const int ax = static_cast<int>(left + (4.0 - (t.y_m - 0.45)) / 0.1 * cell);
  const cv::Vec3b a = with.at<cv::Vec3b>(py, ax);
  EXPECT_GT(a[1], 120);
  EXPECT_LT(a[2], 100);
  WritePng(PictureDir() + "/grid_tracks.png", with);
}

TEST(PicturesTest, CellColoursFollowTheValues) {
  grid::OccupancyGrid grid = UnknownGrid();
  grid.data[grid.Index(10, 10)] = grid::kOccupancyFree;
  grid.data[grid.Index(11, 10)] = grid::kOccupancyObstacleMin;
  grid.data[grid.Index(12, 10)] = grid::kOccupancyMax;
  grid.data[grid.Index(13, 10)] = 30;  // graded, from another producer
  const int cell = 6;
  const cv::Mat image = RenderOccupancyGrid(grid, {}, cell);
  EXPECT_EQ(CellPixel(image, grid, 9, 10, cell), cv::Vec3b(150, 150, 150));
  EXPECT_EQ(CellPixel(image, grid, 10, 10, cell), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(CellPixel(image, grid, 11, 10, cell), cv::Vec3b(0, 140, 255));
  EXPECT_EQ(CellPixel(image, grid, 12, 10, cell), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(CellPixel(image, grid, 13, 10, cell), cv::Vec3b(170, 210, 255));
}

TEST(PicturesTest, DetectionsAreBlueCircles) {
  const grid::OccupancyGrid grid = UnknownGrid();
  const int cell = 6, left = 56, top = 34;
  const cv::Mat image = RenderOccupancyGrid(grid, {DetectionMark{3.05, 0.05, 1.0}}, cell);
  // The circle's edge 0.5 m to the left of the detection.
  const int px = static_cast<int>(left + (4.0 - (0.05 + 0.5)) / 0.1 * cell);
  const int py = static_cast<int>(top + (8.0 - 3.05) / 0.1 * cell);
  int blue = 0;
  for (int dx = -2; dx <= 2; ++dx) {
    const cv::Vec3b v = image.at<cv::Vec3b>(py, px + dx);
    blue += v[0] > 150 && v[2] < 100;
  }
  EXPECT_GT(blue, 0);
}

TEST(PicturesTest, XhMapHeatAndFloorCells) {
  grid::XhMap map;
  map.Reset(grid::XhMapLayout(grid::XhMapOptions{}, 640));
  map.counts[map.layout.Index(13, 15)] = 500;
  map.floor_counts[map.layout.Index(2, 3)] = 40;
  const int cell = 18, left = 64, top = 34;
  const cv::Mat image = RenderXhMap(map, cell);
  EXPECT_EQ(image.cols, left + 20 * cell + 90);
  EXPECT_EQ(image.rows, top + 32 * cell + 44);
  const cv::Vec3b hot = image.at<cv::Vec3b>(top + 15 * cell + 9, left + 13 * cell + 9);
  EXPECT_GT(hot[0] + hot[1] + hot[2], 300);
  EXPECT_EQ(image.at<cv::Vec3b>(top + 3 * cell + 9, left + 2 * cell + 9), cv::Vec3b(70, 60, 20));
  EXPECT_EQ(image.at<cv::Vec3b>(top + 4 * cell + 9, left + 5 * cell + 9), cv::Vec3b(0, 0, 0));
  WritePng(PictureDir() + "/xh_map_plain.png", image);
}

TEST(PicturesTest, WritePngNamesTheFileOnFailure) {
  const cv::Mat image(4, 4, CV_8UC3, cv::Scalar(0, 0, 0));
  try {
    WritePng("/nonexistent-dir/x.png", image);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace xhmap::pictures
