#include "services/common/pictures/pictures.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "services/common/grid/cell_values.h"
#include "services/common/pictures/drawing.h"

namespace xhmap::pictures {
namespace {

const cv::Scalar kRobot(0, 0, 220);
const cv::Scalar kTrack(40, 160, 0);  // green (BGR)

// Occupancy 0..100 as a colour: free white, 65 orange, 100 black; values
// between 1 and 64 (not produced by the table) light orange.
cv::Vec3b OccupancyColour(std::int8_t v) {
  if (v < 0) return {150, 150, 150};
  if (v == 0) return {255, 255, 255};
  const double t = std::clamp(
      (v - grid::kOccupancyObstacleMin) / double(grid::kOccupancyMax - grid::kOccupancyObstacleMin),
      0.0, 1.0);
  const cv::Vec3d orange(0, 140, 255);
  const cv::Vec3d black(0, 0, 0);
  const cv::Vec3d c =
      v < grid::kOccupancyObstacleMin ? cv::Vec3d(170, 210, 255) : orange * (1 - t) + black * t;
  return {static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
          static_cast<std::uint8_t>(c[2])};
}

}  // namespace

cv::Mat RenderOccupancyGrid(const grid::OccupancyGrid& grid,
                            const std::vector<DetectionMark>& detections, int cell_px,
                            const std::vector<TrackMark>& tracks) {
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
  for (const DetectionMark& d : detections) {
    const cv::Point2d p = to_pixel(d.x_m, d.y_m);
    if (!drawable(p)) continue;
    const int r = radius_px(d.width_m);
    cv::circle(image, p, r, cv::Scalar(220, 60, 0), 2, cv::LINE_AA);
    Text(image, Format("%.1f m", std::hypot(d.x_m, d.y_m)),
         cv::Point(static_cast<int>(p.x) + r + 3, static_cast<int>(p.y) + 4), kSmallText,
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
         cv::Point(static_cast<int>(p.x) - r - 26, static_cast<int>(p.y) + 4), kSmallText, kTrack);
  }
  // Legend.
  const int ly = top + h + 44;
  int lx = left;
  const std::pair<const char*, std::int8_t> legend[] = {{"free", grid::kOccupancyFree},
                                                        {"unknown", grid::kOccupancyUnknown},
                                                        {"65", grid::kOccupancyObstacleMin},
                                                        {"100", grid::kOccupancyMax}};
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

cv::Mat RenderXhMap(const grid::XhMap& map, int cell_px) {
  const grid::XhMapLayout& l = map.layout;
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

}  // namespace xhmap::pictures
