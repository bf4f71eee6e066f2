#include "services/obstacle/ukf/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace xhmap::ukf {
namespace {

constexpr int kMarginLeft = 100;
constexpr int kMarginRight = 30;
constexpr int kMarginTop = 50;
constexpr int kMarginBottom = 70;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickFontScale = 0.45;
constexpr double kLabelFontScale = 0.55;
constexpr int kSubpixelShift = 4;  // cv drawing with 1/16 px coordinates

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // A non-empty range with a 5% margin on each side.
  void Finish() {
    if (!(lo <= hi)) {
      lo = 0.0;
      hi = 1.0;
      return;
    }
    if (hi == lo) {
      const double half = lo != 0.0 ? 0.05 * std::abs(lo) : 0.5;
      lo -= half;
      hi += half;
    }
    const double margin = 0.05 * (hi - lo);
    lo -= margin;
    hi += margin;
  }
};

double TickStep(const std::vector<double>& ticks) {
  return ticks.size() >= 2 ? ticks[1] - ticks[0] : 1.0;
}

void PutTextCentred(cv::Mat& img, const std::string& text, cv::Point centre, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::putText(img, text, {centre.x - size.width / 2, centre.y + size.height / 2}, kFont, scale,
              kBlack, 1, cv::LINE_AA);
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / magnitude;
  const double step = (n < 1.5 ? 1.0 : n < 3.0 ? 2.0 : n < 7.0 ? 5.0 : 10.0) * magnitude;
  const double first = std::ceil(lo / step - 1e-9);
  for (double i = first; i * step <= hi + 1e-9 * step; i += 1.0) {
    const double v = i * step;
    ticks.push_back(v == 0.0 ? 0.0 : v);
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  const int decimals =
      step > 0.0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text == "-0" || text.find_first_not_of("-0.") == std::string::npos) {
    text = text.find('.') == std::string::npos ? "0" : text.substr(text[0] == '-' ? 1 : 0);
  }
  return text;
}

cv::Rect PlotArea(const PlotOptions& options) {
  return {kMarginLeft, kMarginTop, options.width_px - kMarginLeft - kMarginRight,
          options.height_px - kMarginTop - kMarginBottom};
}

cv::Mat DrawPlot(const PlotOptions& options, const std::vector<PlotSeries>& series) {
  cv::Mat img(options.height_px, options.width_px, CV_8UC3, kWhite);
  const cv::Rect area = PlotArea(options);
  Range xr;
  Range yr;
  for (const auto& s : series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xr.Add(s.x[i]);
        yr.Add(s.y[i]);
      }
    }
  }
  xr.Finish();
  yr.Finish();
  const auto to_px = [&](double x, double y) {
    const double px = area.x + (x - xr.lo) / (xr.hi - xr.lo) * area.width;
    const double py = area.y + (1.0 - (y - yr.lo) / (yr.hi - yr.lo)) * area.height;
    return cv::Point(static_cast<int>(std::lround(px * (1 << kSubpixelShift))),
                     static_cast<int>(std::lround(py * (1 << kSubpixelShift))));
  };
  const auto to_int = [](cv::Point p) {
    return cv::Point(p.x >> kSubpixelShift, p.y >> kSubpixelShift);
  };

  // Grid, ticks and their labels.
  const std::vector<double> xt = NiceTicks(xr.lo, xr.hi, 8);
  const std::vector<double> yt = NiceTicks(yr.lo, yr.hi, 6);
  for (double t : xt) {
    const cv::Point p = to_int(to_px(t, yr.lo));
    cv::line(img, {p.x, area.y}, {p.x, area.y + area.height}, kGrid, 1);
    cv::line(img, {p.x, area.y + area.height}, {p.x, area.y + area.height + 5}, kBlack, 1);
    PutTextCentred(img, FormatTick(t, TickStep(xt)), {p.x, area.y + area.height + 18},
                   kTickFontScale);
  }
  for (double t : yt) {
    const cv::Point p = to_int(to_px(xr.lo, t));
    cv::line(img, {area.x, p.y}, {area.x + area.width, p.y}, kGrid, 1);
    cv::line(img, {area.x - 5, p.y}, {area.x, p.y}, kBlack, 1);
    const std::string text = FormatTick(t, TickStep(yt));
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, kFont, kTickFontScale, 1, &baseline);
    cv::putText(img, text, {area.x - 9 - size.width, p.y + size.height / 2}, kFont, kTickFontScale,
                kBlack, 1, cv::LINE_AA);
  }

  // Data, clipped to the plot area.
  cv::Mat plot = img(area);
  const cv::Point origin(area.x << kSubpixelShift, area.y << kSubpixelShift);
  for (const auto& s : series) {
    std::vector<cv::Point> points;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        points.push_back(to_px(s.x[i], s.y[i]) - origin);
    }
    if (s.style == SeriesStyle::kLine) {
      if (points.size() >= 2) {
        cv::polylines(plot, points, false, s.color_bgr, s.thickness_px, cv::LINE_AA,
                      kSubpixelShift);
      }
    } else {
      for (const auto& p : points) {
        cv::circle(plot, p, s.thickness_px << kSubpixelShift, s.color_bgr, cv::FILLED, cv::LINE_AA,
                   kSubpixelShift);
      }
    }
  }
  cv::rectangle(img, area, kBlack, 1);

  // Legend in the top right corner of the plot area.
  int legend_width = 0;
  for (const auto& s : series) {
    int baseline = 0;
    legend_width =
        std::max(legend_width, cv::getTextSize(s.label, kFont, kTickFontScale, 1, &baseline).width);
  }
  if (!series.empty()) {
    constexpr int kRow = 20;
    const int w = legend_width + 60;
    const int h = kRow * static_cast<int>(series.size()) + 8;
    const cv::Rect box(area.x + area.width - w - 8, area.y + 8, w, h);
    cv::rectangle(img, box, kWhite, cv::FILLED);
    cv::rectangle(img, box, kBlack, 1);
    for (std::size_t i = 0; i < series.size(); ++i) {
      const int y = box.y + 14 + kRow * static_cast<int>(i);
      const auto& s = series[i];
      if (s.style == SeriesStyle::kLine) {
        cv::line(img, {box.x + 8, y}, {box.x + 40, y}, s.color_bgr, std::max(s.thickness_px, 2),
                 cv::LINE_AA);
      } else {
        cv::circle(img, {box.x + 24, y}, std::max(s.thickness_px, 2), s.color_bgr, cv::FILLED,
                   cv::LINE_AA);
      }
      cv::putText(img, s.label, {box.x + 48, y + 5}, kFont, kTickFontScale, kBlack, 1, cv::LINE_AA);
    }
  }

  // Title and axis labels; the y label is drawn sideways.
  PutTextCentred(img, options.title, {area.x + area.width / 2, kMarginTop / 2}, kLabelFontScale);
  PutTextCentred(img, options.x_label, {area.x + area.width / 2, options.height_px - 22},
                 kLabelFontScale);
  if (!options.y_label.empty()) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(options.y_label, kFont, kLabelFontScale, 1, &baseline);
    cv::Mat label(size.height + baseline + 4, size.width + 4, CV_8UC3, kWhite);
    cv::putText(label, options.y_label, {2, size.height + 2}, kFont, kLabelFontScale, kBlack, 1,
                cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x = 12;
    const int y = area.y + area.height / 2 - rotated.rows / 2;
    if (y >= 0 && y + rotated.rows <= img.rows && x + rotated.cols <= img.cols) {
      rotated.copyTo(img(cv::Rect(x, y, rotated.cols, rotated.rows)));
    }
  }
  return img;
}

}  // namespace xhmap::ukf
