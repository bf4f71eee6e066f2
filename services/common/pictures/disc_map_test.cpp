#include "services/common/pictures/disc_map.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace xhmap::pictures {
namespace {

constexpr double kPi = 3.14159265358979323846;

DiscCamera TestCamera() { return {486.0, 0.12, 319.5}; }

// 20 bands of 32 columns, bins at the integer disparities 9..40 px.
grid::XhMap EmptyMap() {
  grid::XhMap map;
  map.Reset(grid::XhMapLayout(grid::XhMapOptions{}, 640));
  return map;
}

struct Blob {
  int pixels = 0;
  cv::Point2d centroid;
  int width_px = 0;  // on the row through the centroid
};

Blob Measure(const cv::Mat& image) {
  Blob b;
  double sx = 0.0;
  double sy = 0.0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      if (image.at<unsigned char>(r, c) != kDiscMapDisc) continue;
      ++b.pixels;
      sx += c + 0.5;
      sy += r + 0.5;
    }
  }
  if (b.pixels == 0) return b;
  b.centroid = {sx / b.pixels, sy / b.pixels};
  const int row = static_cast<int>(b.centroid.y);
  for (int c = 0; c < image.cols; ++c) {
    b.width_px += image.at<unsigned char>(row, c) == kDiscMapDisc ? 1 : 0;
  }
  return b;
}

// Band 15 (columns 480..511, centre 495.5 px), bin of d = 27 px: Z = f B / d
// = 2.16 m, X = (495.5 - 319.5) Z / f = 0.7822 m.
TEST(DiscMapTest, DiscAtTheCellsPositionWithDiameterQTimesC) {
  grid::XhMap map = EmptyMap();
  const int bin = 27 - 9;
  map.counts[map.layout.Index(15, bin)] = 40;
  DiscMapOptions o;
  o.scale_px_per_count = 0.5;  // D = 20 px
  cv::Mat image;
  RenderDiscMap(map, TestCamera(), o, image);
  ASSERT_EQ(image.type(), CV_8UC1);
  EXPECT_EQ(image.size(), cv::Size(400, 300));
  const Blob b = Measure(image);
  const double z = 486.0 * 0.12 / 27.0;
  const double x = 176.0 * z / 486.0;
  // Camera at the bottom centre: 2 cm per pixel.
  EXPECT_NEAR(b.centroid.x, 200.0 + x / 0.02, 0.5);
  EXPECT_NEAR(b.centroid.y, 300.0 - z / 0.02, 0.5);
  EXPECT_NEAR(b.width_px, 20, 1);
  EXPECT_NEAR(b.pixels, kPi * 100.0, 0.05 * kPi * 100.0);
}

TEST(DiscMapTest, ZeroCountsDrawNothing) {
  const grid::XhMap map = EmptyMap();
  cv::Mat image;
  RenderDiscMap(map, TestCamera(), DiscMapOptions{}, image);
  EXPECT_EQ(Measure(image).pixels, 0);
  EXPECT_EQ(cv::countNonZero(image != kDiscMapEmpty), 0);
}

// max_diameter_px = 20: q c = 19 is drawn as it is, q c = 24 at 20 px.
TEST(DiscMapTest, DiameterIsClamped) {
  const auto area = [](std::uint32_t q) {
    grid::XhMap map = EmptyMap();
    map.counts[map.layout.Index(10, 10)] = q;
    DiscMapOptions o;
    o.scale_px_per_count = 1.0;
    o.max_diameter_px = 20.0;
    cv::Mat image;
    RenderDiscMap(map, TestCamera(), o, image);
    return Measure(image).pixels;
  };
  const auto disc = [](double d) { return kPi * d * d / 4.0; };
  EXPECT_NEAR(area(19), disc(19.0), 0.05 * disc(19.0));
  EXPECT_NEAR(area(20), disc(20.0), 0.05 * disc(20.0));
  EXPECT_NEAR(area(21), disc(20.0), 0.05 * disc(20.0));
  EXPECT_NEAR(area(24), disc(20.0), 0.05 * disc(20.0));
  EXPECT_LT(area(19), area(20));
  EXPECT_EQ(area(21), area(20));
}

TEST(DiscMapTest, DiscsOffThePictureAreCut) {
  grid::XhMap map = EmptyMap();
  // d = 9 px is Z = 6.48 m, beyond the 6 m picture.
  map.counts[map.layout.Index(10, 0)] = 60;
  cv::Mat image;
  RenderDiscMap(map, TestCamera(), DiscMapOptions{}, image);
  EXPECT_EQ(Measure(image).pixels, 0);
}

TEST(DiscMapTest, OptionsAreChecked) {
  DiscMapOptions o;
  EXPECT_NO_THROW(ValidateDiscMapOptions(o));
  o.scale_px_per_count = 0.0;
  EXPECT_THROW(ValidateDiscMapOptions(o), std::invalid_argument);
  o = {};
  o.width_m = 4096 * o.resolution_m;
  EXPECT_NO_THROW(ValidateDiscMapOptions(o));
  o.width_m = 4097 * o.resolution_m;
  EXPECT_THROW(ValidateDiscMapOptions(o), std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::pictures
