#include "services/obstacle/ukf/plot.h"

#include <gtest/gtest.h>

namespace xhmap::ukf {
namespace {

constexpr double kPrecision = 1e-12;

void ExpectTicks(const std::vector<double>& got, const std::vector<double>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], kPrecision) << i;
}

TEST(PlotTest, NiceTicks) {
  ExpectTicks(NiceTicks(0.0, 1.0, 5), {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});
  ExpectTicks(NiceTicks(1.31, 1.62, 6), {1.35, 1.40, 1.45, 1.50, 1.55, 1.60});
  ExpectTicks(NiceTicks(-3.0, 7.0, 5), {-2.0, 0.0, 2.0, 4.0, 6.0});
  ExpectTicks(NiceTicks(0.0, 500.0, 8), {0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500});
  EXPECT_TRUE(NiceTicks(1.0, 1.0, 5).empty());
  EXPECT_TRUE(NiceTicks(0.0, NAN, 5).empty());
}

TEST(PlotTest, TickLabels) {
  EXPECT_EQ(FormatTick(1.35, 0.05), "1.35");
  EXPECT_EQ(FormatTick(1.4, 0.05), "1.40");
  EXPECT_EQ(FormatTick(-0.0, 0.2), "0.0");
  EXPECT_EQ(FormatTick(-1e-17, 0.2), "0.0");
  EXPECT_EQ(FormatTick(100.0, 50.0), "100");
  EXPECT_EQ(FormatTick(0.0125, 0.0005), "0.0125");
}

TEST(PlotTest, DrawsSeriesInsideTheAxes) {
  PlotOptions options;
  options.width_px = 400;
  options.height_px = 300;
  const cv::Scalar red(0, 0, 255);
  // y spans [0, 2] (plus margins); the red line at y = 1 is halfway up.
  const std::vector<PlotSeries> series = {
      {"range", {0.0, 10.0}, {0.0, 2.0}, cv::Scalar(0, 255, 0), SeriesStyle::kDots, 1},
      {"one", {0.0, 10.0}, {1.0, 1.0}, red, SeriesStyle::kLine, 1}};
  const cv::Mat img = DrawPlot(options, series);
  ASSERT_EQ(img.cols, 400);
  ASSERT_EQ(img.rows, 300);
  ASSERT_EQ(img.type(), CV_8UC3);
  const cv::Rect area = PlotArea(options);
  const int row = area.y + area.height / 2;
  int red_pixels = 0;
  for (int x = area.x + 5; x < area.x + 60; ++x) {
    const cv::Vec3b p = img.at<cv::Vec3b>(row, x);
    if (p[2] > 200 && p[1] < 120 && p[0] < 120) ++red_pixels;
  }
  EXPECT_GT(red_pixels, 40);
  // The image corner stays background.
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
}

}  // namespace
}  // namespace xhmap::ukf
