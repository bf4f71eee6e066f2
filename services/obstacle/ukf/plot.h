#ifndef XHMAP_UKF_PLOT_H_
#define XHMAP_UKF_PLOT_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

// Small 2D plots drawn with OpenCV (axes, ticks, legend), for the figures of
// the paper's UKF experiment.
namespace xhmap::ukf {

enum class SeriesStyle { kLine, kDots };

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  cv::Scalar color_bgr{0, 0, 0};
  SeriesStyle style = SeriesStyle::kLine;
  int thickness_px = 1;  // line width, or dot radius
};

struct PlotOptions {
  int width_px = 960;
  int height_px = 540;
  std::string title;
  std::string x_label;
  std::string y_label;
};

// Ticks at multiples of 1, 2 or 5 x 10^k inside [lo, hi], about 'target' of
// them; empty for an empty or non-finite range.
std::vector<double> NiceTicks(double lo, double hi, int target);

// A tick label with as many decimals as the tick step needs.
std::string FormatTick(double value, double step);

// Draws the series on a white CV_8UC3 image. The axes cover every finite
// point of every series with a 5% margin.
cv::Mat DrawPlot(const PlotOptions& options, const std::vector<PlotSeries>& series);

// Plot area inside the image for 'options' (where data is drawn).
cv::Rect PlotArea(const PlotOptions& options);

}  // namespace xhmap::ukf

#endif  // XHMAP_UKF_PLOT_H_
