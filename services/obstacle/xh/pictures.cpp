#include "services/obstacle/xh/pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace xhmap::xh {
namespace {

const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kFaint(200, 200, 200);
const cv::Scalar kRobot(0, 0, 220);
const cv::Scalar kTrack(40, 160, 0);  // green (BGR)
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kSmall = 0.4;

std::string Format(const char* format, double x) {
  char text[64];
  std::snprintf(text, sizeof(text), format, x);
  return text;
}

void Text(cv::Mat& image, const std::string& text, cv::Point at, double scale = kSmall,
          const cv::Scalar& colour = kInk) {
  cv::putText(image, text, at, kFont, scale, colour, 1, cv::LINE_AA);
}

// Occupancy 0..100 as a colour: free white, 65 orange, 100 black; values
// between 1 and 64 (not produced by the table) light orange.
cv::Vec3b OccupancyColour(std::int8_t v) {
  if (v < 0) return {150, 150, 150};
  if (v == 0) return {255, 255, 255};
  const double t = std::clamp(
      (v - kOccupancyOccupiedMin) / double(kOccupancyOccupiedMax - kOccupancyOccupiedMin), 0.0,
      1.0);
  const cv::Vec3d orange(0, 140, 255);
  const cv::Vec3d black(0, 0, 0);
  const cv::Vec3d c =
      v < kOccupancyOccupiedMin ? cv::Vec3d(170, 210, 255) : orange * (1 - t) + black * t;
  return {static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
          static_cast<std::uint8_t>(c[2])};
}

}  // namespace

cv::Mat RenderOccupancyGrid(const OccupancyGrid& grid, const std::vector<Detection>& detections,
                            int cell_px, const std::vector<TrackMark>& tracks) {
  const int left = 56, right = 24, top = 34, bottom = 64;
  const int w = grid.height * cell_px;  // y across
  const int h = grid.width * cell_px;   // x up
  cv::Mat image(top + h + bottom, std::max(left + w + right, 470), CV_8UC3, kBackground);
  const double res = grid.resolution_m;
  const double x_max = grid.origin_x_m + grid.width * res;
  const double y_max = grid.origin_y_m + grid.height * res;
  auto to_pixel = [&](double x, double y) {
    return cv::Point2d(left + (y_max - y) / res * cell_px, top + (x_max - x) / res * cell_px);
  };
  // A mark is drawn only near the picture, with a radius it can hold: the
  // positions and sizes of received tracks can be anything, and no int
  // holds most doubles.
  const double near_px = 4.0 * (image.cols + image.rows);
  auto drawable = [&](const cv::Point2d& p) {
    return std::abs(p.x) < near_px && std::abs(p.y) < near_px;
  };
  auto radius_px = [&](double width_m) {
    const double r = 0.5 * width_m / res * cell_px;
    return std::isfinite(r) ? static_cast<int>(std::clamp(r, 4.0, near_px)) : 4;
  };
  cv::Mat area = image(cv::Rect(left, top, w, h));
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) {
      const cv::Rect cell((grid.height - 1 - row) * cell_px, (grid.width - 1 - col) * cell_px,
                          cell_px, cell_px);
      area(cell).setTo(cv::Scalar(OccupancyColour(grid.At(col, row))));
    }
  }
  // Metre lines only for a metric extent that has them (a received grid
  // can claim any origin: past 2^53 m adding 1 m changes nothing).
  const bool metre_lines = std::abs(grid.origin_x_m) < 1e6 && std::abs(grid.origin_y_m) < 1e6 &&
                           x_max - grid.origin_x_m < 1e4 && y_max - grid.origin_y_m < 1e4;
  for (double x = std::ceil(grid.origin_x_m); metre_lines && x <= x_max + 1e-9; x += 1.0) {
    const int py = static_cast<int>(std::lround(to_pixel(x, 0.0).y));
    cv::line(image, {left, py}, {left + w - 1, py}, kFaint, 1);
    Text(image, Format("%.0f", x), {left - 26, py + 4});
  }
  for (double y = std::ceil(grid.origin_y_m); metre_lines && y <= y_max + 1e-9; y += 1.0) {
    const int px = static_cast<int>(std::lround(to_pixel(0.0, y).x));
    cv::line(image, {px, top}, {px, top + h - 1}, kFaint, 1);
    Text(image, Format("%.0f", y), {px - 6, top + h + 14});
  }
  cv::rectangle(image, {left - 1, top - 1}, {left + w, top + h}, kInk, 1);
  Text(image, "x [m]", {6, top - 8});
  Text(image, "y [m] (left is +y)", {left + w / 2 - 60, top + h + 30});
  Text(image, Format("occupancy grid, base_link, %.2f m cells", res), {left, 22}, 0.5);
  // The robot: base_link origin, pointing along +x.
  const cv::Point2d o = to_pixel(0.0, 0.0);
  if (drawable(o)) {
    const double s = std::max(6.0, static_cast<double>(radius_px(0.5)));
    std::vector<cv::Point> tri = {
        cv::Point(static_cast<int>(o.x), static_cast<int>(o.y - 1.5 * s)),
        cv::Point(static_cast<int>(o.x - s), static_cast<int>(o.y + 0.5 * s)),
        cv::Point(static_cast<int>(o.x + s), static_cast<int>(o.y + 0.5 * s))};
    cv::fillConvexPoly(image, tri, kRobot, cv::LINE_AA);
  }
  // Detections: a circle of the obstacle's width and its distance.
  for (const Detection& d : detections) {
    const cv::Point2d p = to_pixel(d.x_m, d.y_m);
    if (!drawable(p)) continue;
    const int r = radius_px(d.width_m);
    cv::circle(image, p, r, cv::Scalar(220, 60, 0), 2, cv::LINE_AA);
    Text(image, Format("%.1f m", std::hypot(d.x_m, d.y_m)),
         cv::Point(static_cast<int>(p.x) + r + 3, static_cast<int>(p.y) + 4), kSmall,
         cv::Scalar(220, 60, 0));
  }
  // Tracks: a circle of the obstacle's width, its id, one second ahead.
  for (const TrackMark& t : tracks) {
    const cv::Point2d p = to_pixel(t.x_m, t.y_m);
    if (!drawable(p)) continue;
    const int r = radius_px(t.width_m);
    cv::circle(image, p, r, kTrack, 2, cv::LINE_AA);
    const cv::Point2d ahead = to_pixel(t.x_m + t.vx_mps, t.y_m + t.vy_mps);
    if (drawable(ahead) && std::hypot(ahead.x - p.x, ahead.y - p.y) >= 2.0) {
      cv::arrowedLine(image, p, ahead, kTrack, 2, cv::LINE_AA, 0, 0.3);
    }
    Text(image, Format("#%.0f", static_cast<double>(t.id)),
         cv::Point(static_cast<int>(p.x) - r - 26, static_cast<int>(p.y) + 4), kSmall, kTrack);
  }
  // Legend.
  const int ly = top + h + 44;
  int lx = left;
  const std::pair<const char*, std::int8_t> legend[] = {
      {"free", kOccupancyFree}, {"unknown", kOccupancyUnknown}, {"65", 65}, {"100", 100}};
  for (const auto& [name, value] : legend) {
    cv::rectangle(image, {lx, ly}, {lx + 12, ly + 12}, cv::Scalar(OccupancyColour(value)),
                  cv::FILLED);
    cv::rectangle(image, {lx, ly}, {lx + 12, ly + 12}, kInk, 1);
    Text(image, name, {lx + 16, ly + 11});
    lx += 84;
  }
  if (!detections.empty()) {
    cv::circle(image, {lx + 6, ly + 6}, 6, cv::Scalar(220, 60, 0), 2, cv::LINE_AA);
    Text(image, "detection", {lx + 16, ly + 11});
    lx += 96;
  }
  if (!tracks.empty()) {
    cv::circle(image, {lx + 6, ly + 6}, 6, kTrack, 2, cv::LINE_AA);
    Text(image, "track, 1 s ahead", {lx + 16, ly + 11});
  }
  return image;
}

cv::Mat RenderXhMap(const XhMap& map, int cell_px) {
  const XhMapLayout& l = map.layout;
  const int left = 64, right = 90, top = 34, bottom = 44;
  const int w = l.bands() * cell_px;
  const int h = l.bins() * cell_px;
  cv::Mat image(top + h + bottom, left + w + right, CV_8UC3, kBackground);
  std::uint32_t max_count = 1;
  for (const auto c : map.counts) max_count = std::max(max_count, c);
  const double scale = 255.0 / std::log1p(static_cast<double>(max_count));
  cv::Mat level(1, 1, CV_8UC1);
  cv::Mat colour;
  for (int band = 0; band < l.bands(); ++band) {
    for (int bin = 0; bin < l.bins(); ++bin) {
      const std::uint32_t c = map.Count(band, bin);
      const cv::Rect cell(left + band * cell_px, top + bin * cell_px, cell_px, cell_px);
      cv::Scalar fill(0, 0, 0);
      if (c > 0) {
        level.at<std::uint8_t>(0, 0) =
            static_cast<std::uint8_t>(std::lround(std::log1p(static_cast<double>(c)) * scale));
        cv::applyColorMap(level, colour, cv::COLORMAP_INFERNO);
        fill = cv::Scalar(colour.at<cv::Vec3b>(0, 0));
      } else if (map.floor_counts[l.Index(band, bin)] > 0) {
        fill = cv::Scalar(70, 60, 20);  // only floor seen here
      }
      image(cell).setTo(fill);
    }
  }
  cv::rectangle(image, {left - 1, top - 1}, {left + w, top + h}, kInk, 1);
  for (int band = 0; band < l.bands(); band += std::max(1, l.bands() / 10)) {
    Text(image, std::to_string(band), {left + band * cell_px + 2, top + h + 14});
  }
  Text(image, "band (image columns, left to right)", {left, top + h + 32});
  const int step = std::max(1, l.bins() / 8);
  for (int bin = 0; bin < l.bins(); bin += step) {
    Text(image, Format("%.0f", l.BinCentre(bin)),
         {left - 30, top + bin * cell_px + cell_px / 2 + 4});
  }
  Text(image, "d [px]", {6, top - 8});
  Text(image, "XH-map: pixels per (band, disparity bin); far at the top", {left, 22}, 0.5);
  // Colour bar.
  const int bx = left + w + 16;
  for (int y = 0; y < h; ++y) {
    level.at<std::uint8_t>(0, 0) = static_cast<std::uint8_t>(255 - 255 * y / std::max(1, h - 1));
    cv::applyColorMap(level, colour, cv::COLORMAP_INFERNO);
    cv::line(image, {bx, top + y}, {bx + 14, top + y}, cv::Scalar(colour.at<cv::Vec3b>(0, 0)));
  }
  cv::rectangle(image, {bx - 1, top - 1}, {bx + 15, top + h}, kInk, 1);
  Text(image, std::to_string(max_count), {bx + 18, top + 10});
  Text(image, "1", {bx + 18, top + h});
  cv::rectangle(image, {bx, top + h + 20}, {bx + 14, top + h + 32}, cv::Scalar(70, 60, 20),
                cv::FILLED);
  Text(image, "floor", {bx + 18, top + h + 31});
  return image;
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

void WritePng(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the picture");
}

}  // namespace xhmap::xh
