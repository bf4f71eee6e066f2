#include "clients/grid_viewer/snapshots.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>


namespace xhmap::clients {

bool FromGridMessage(const nav_msgs::msg::dds_::OccupancyGrid_& msg, xh::OccupancyGrid& out) {
  const std::size_t cells = static_cast<std::size_t>(msg.info().width()) * msg.info().height();
  if (cells == 0 || msg.data().size() != cells || !(msg.info().resolution() > 0.0f)) return false;
  out.resolution_m = msg.info().resolution();
  out.width = static_cast<int>(msg.info().width());
  out.height = static_cast<int>(msg.info().height());
  out.origin_x_m = msg.info().origin().position().x();
  out.origin_y_m = msg.info().origin().position().y();
  out.data.assign(reinterpret_cast<const std::int8_t*>(msg.data().data()),
                  reinterpret_cast<const std::int8_t*>(msg.data().data()) + cells);
  return true;
}

bool FromXHMapMessage(const xhmap_msgs::msg::dds_::XHMap_& msg, xh::XhMap& out) {
  const std::size_t cells = static_cast<std::size_t>(msg.bands()) * msg.bins();
  if (cells == 0 || msg.counts().size() != cells || msg.band_width() == 0 ||
      !(msg.max_disparity() > msg.min_disparity())) {
    return false;
  }
  // The message carries bin edges; the layout takes bin centres.
  xh::XhMapOptions options;
  options.band_count = static_cast<int>(msg.bands());
  options.bin_width_px = (msg.max_disparity() - msg.min_disparity()) / msg.bins();
  options.min_disparity_px = msg.min_disparity() + options.bin_width_px / 2;
  options.max_disparity_px = msg.max_disparity() - options.bin_width_px / 2;
  try {
    out.Reset(xh::XhMapLayout(options, static_cast<int>(msg.bands() * msg.band_width())));
  } catch (const std::invalid_argument&) {
    return false;
  }
  if (static_cast<std::size_t>(out.layout.cells()) != cells) return false;
  out.counts.assign(msg.counts().begin(), msg.counts().end());
  return true;
}

void FromTracksMessage(const xhmap_msgs::msg::dds_::ObstacleArray_& msg,
                       std::vector<xh::TrackMark>& marks, std::vector<TrackLine>& lines) {
  marks.clear();
  lines.clear();
  for (const auto& o : msg.obstacles()) {
    xh::TrackMark t;
    t.id = o.id();
    t.x_m = o.position().x();
    t.y_m = o.position().y();
    t.vx_mps = o.velocity().x();
    t.vy_mps = o.velocity().y();
    t.width_m = o.size().y();
    if (!std::isfinite(t.x_m) || !std::isfinite(t.y_m) || !std::isfinite(t.vx_mps) ||
        !std::isfinite(t.vy_mps)) {
      continue;
    }
    if (!std::isfinite(t.width_m) || t.width_m < 0.0) t.width_m = 0.0;
    marks.push_back(t);
    lines.push_back(TrackLine{t.id, t.x_m, t.y_m, t.vx_mps, t.vy_mps, o.detection_count(), o.age()});
  }
}

namespace {

void WriteAtomically(const std::string& path, const cv::Mat& image) {
  const std::string part = path + ".part.png";
  xh::WritePng(part, image);
  if (std::rename(part.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot replace " + path);
  }
}

}  // namespace

void WriteSnapshots(const std::string& dir, const xh::OccupancyGrid& grid, const xh::XhMap* map,
                    const std::vector<xh::TrackMark>& tracks) {
  WriteAtomically(dir + "/grid.png", xh::RenderOccupancyGrid(grid, {}, 6, tracks));
  if (map != nullptr && map->layout.cells() > 0) {
    WriteAtomically(dir + "/xhmap.png", xh::RenderXhMap(*map));
  }
}

}  // namespace xhmap::clients
