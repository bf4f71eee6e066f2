#include "services/obstacle/xh/stage_pictures.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "services/common/pictures/drawing.h"

namespace xhmap::xh {

using pictures::Format;
using pictures::kBackground;
using pictures::kInk;
using pictures::Text;

std::vector<pictures::DetectionMark> DetectionMarks(const std::vector<Detection>& detections) {
  std::vector<pictures::DetectionMark> marks;
  marks.reserve(detections.size());
  for (const Detection& d : detections) marks.push_back({d.x_m, d.y_m, d.width_m});
  return marks;
}

cv::Mat RenderFloorOverlay(const ReferenceXhStage& stage, const XhStageParams& params,
                           double max_disparity_px) {
  cv::Mat d;
  stage.compensated().convertTo(d, CV_32F);
  const int left = 10, top = 34, bottom = 56;
  cv::Mat image(top + d.rows + bottom, left + std::max(d.cols, 560) + 10, CV_8UC3, kBackground);
  cv::Mat scaled;
  d.convertTo(scaled, CV_8U, 255.0 / std::max(1e-6, max_disparity_px));
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  // Colours outside the JET map: floor magenta, height band light grey.
  const cv::Vec3b floor_colour(200, 60, 200), band_colour(215, 215, 215);
  for (int v = 0; v < d.rows; ++v) {
    const float* dv = d.ptr<float>(v);
    const std::uint8_t* floor = stage.floor_removed_mask().ptr<std::uint8_t>(v);
    const std::uint8_t* band = stage.band_removed_mask().ptr<std::uint8_t>(v);
    cv::Vec3b* out = colour.ptr<cv::Vec3b>(v);
    for (int u = 0; u < d.cols; ++u) {
      if (!(dv[u] > 0.0f && std::isfinite(dv[u]))) {
        out[u] = {0, 0, 0};
      } else if (floor[u]) {
        out[u] = floor_colour;
      } else if (band[u]) {
        out[u] = band_colour;
      } else if (params.layout.BinOf(dv[u]) < 0) {
        out[u] = out[u] * 0.35;  // outside the XH-map range
      }
      if (v < params.first_row) out[u] = out[u] * 0.3;
    }
  }
  colour.copyTo(image(cv::Rect(left, top, d.cols, d.rows)));
  cv::rectangle(image, {left - 1, top - 1}, {left + d.cols, top + d.rows}, kInk, 1);
  if (params.first_row > 0) {
    cv::line(image, {left, top + params.first_row}, {left + d.cols - 1, top + params.first_row},
             cv::Scalar(255, 255, 255), 1);
  }
  Text(image, "disparity (near = red) after roll compensation", {left, 22}, 0.5);
  const int ly = top + d.rows + 14;
  const std::pair<const char*, cv::Vec3b> legend[] = {{"floor removed", floor_colour},
                                                      {"height band removed", band_colour},
                                                      {"no match", {0, 0, 0}}};
  int lx = left;
  for (const auto& [name, c] : legend) {
    cv::rectangle(image, {lx, ly}, {lx + 12, ly + 12}, cv::Scalar(c), cv::FILLED);
    cv::rectangle(image, {lx, ly}, {lx + 12, ly + 12}, kInk, 1);
    Text(image, name, {lx + 16, ly + 11});
    lx += 170;
  }
  Text(image, "darkened: outside the XH-map range; above the white line: top rows not used",
       {left, ly + 30});
  return image;
}

cv::Mat RenderVDisparity(const VDisparity& vd, const CalibrationResult& result, int level_px) {
  const int left = 50, top = 34, bottom = 44, right = 16;
  const int w = vd.levels() * level_px;
  const int h = vd.rows();
  cv::Mat image(top + h + bottom, std::max(left + w + right, 460), CV_8UC3, kBackground);
  cv::Mat counts(h, vd.levels(), CV_64F, cv::Scalar(0.0));
  double max_count = 1.0;
  for (int fine = 0; fine < vd.fine_bins(); ++fine) {
    const int level = fine / vd.sub_levels();
    for (int v = 0; v < h; ++v) counts.at<double>(v, level) += vd.Fine(fine, v);
  }
  cv::minMaxLoc(counts, nullptr, &max_count);
  cv::Mat grey(h, w, CV_8UC1);
  for (int v = 0; v < h; ++v) {
    for (int x = 0; x < w; ++x) {
      const double c = counts.at<double>(v, x / level_px);
      grey.at<std::uint8_t>(v, x) = static_cast<std::uint8_t>(
          255 - std::lround(255.0 * std::log1p(c) / std::log1p(std::max(1.0, max_count))));
    }
  }
  cv::Mat area = image(cv::Rect(left, top, w, h));
  cv::cvtColor(grey, area, cv::COLOR_GRAY2BGR);
  auto to_x = [&](double d) {
    return left + (d - vd.LevelCentre(0)) / (vd.LevelCentre(1) - vd.LevelCentre(0)) * level_px +
           0.5 * level_px;
  };
  if (result.status == CalibrationStatus::kOk) {
    const FloorBand& b = result.calibration.band;
    const double d0 = vd.LevelCentre(0), d1 = vd.LevelCentre(vd.levels() - 1);
    const cv::Rect plot(left, top, w, h);
    for (const double offset : {-b.spread_rows, 0.0, b.spread_rows}) {
      cv::Point p0(static_cast<int>(to_x(d0)), static_cast<int>(top + FloorRow(b, d0) + offset));
      cv::Point p1(static_cast<int>(to_x(d1)), static_cast<int>(top + FloorRow(b, d1) + offset));
      if (!cv::clipLine(plot, p0, p1)) continue;
      cv::line(image, p0, p1, offset == 0.0 ? cv::Scalar(0, 170, 255) : cv::Scalar(200, 160, 0), 1,
               cv::LINE_AA);
    }
  }
  for (const LevelPoint& p : result.points) {
    cv::circle(image, {static_cast<int>(to_x(p.disparity_px)), static_cast<int>(top + p.row_px)}, 3,
               p.inlier ? cv::Scalar(0, 160, 0) : cv::Scalar(0, 0, 230), 1, cv::LINE_AA);
  }
  cv::rectangle(image, {left - 1, top - 1}, {left + w, top + h}, kInk, 1);
  for (int level = 0; level < vd.levels(); level += std::max(1, vd.levels() / 8)) {
    Text(image, Format("%.0f", vd.LevelCentre(level)), {left + level * level_px, top + h + 14});
  }
  for (int v = 100; v < h; v += 100) Text(image, std::to_string(v), {8, top + v + 4});
  Text(image, "disparity d [px]", {left, top + h + 32});
  Text(image, "row v", {8, top - 8});
  Text(image, "v-disparity: peaks (green in, red out), fit and band", {left, 22}, 0.5);
  return image;
}

}  // namespace xhmap::xh
