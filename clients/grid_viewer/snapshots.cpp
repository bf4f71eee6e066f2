#include "clients/grid_viewer/snapshots.h"

#include <cmath>

#include "services/common/pictures/snapshots.h"

namespace xhmap::clients {

void FromTracksMessage(const xhmap_msgs::msg::dds_::ObstacleArray_& msg,
                       std::vector<pictures::TrackMark>& marks, std::vector<TrackLine>& lines) {
  marks.clear();
  lines.clear();
  for (const auto& o : msg.obstacles()) {
    pictures::TrackMark t;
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
    lines.push_back(
        TrackLine{t.id, t.x_m, t.y_m, t.vx_mps, t.vy_mps, o.detection_count(), o.age()});
  }
}

bool FromMonoImageMessage(const sensor_msgs::msg::dds_::Image_& msg, cv::Mat& out) {
  const std::size_t width = msg.width();
  const std::size_t height = msg.height();
  if (msg.encoding() != "mono8" || width == 0 || height == 0 || msg.step() < width ||
      msg.data().size() < static_cast<std::size_t>(msg.step()) * height) {
    return false;
  }
  const cv::Mat view(static_cast<int>(height), static_cast<int>(width), CV_8UC1,
                     const_cast<std::uint8_t*>(msg.data().data()), msg.step());
  view.copyTo(out);
  return true;
}

void WriteDiscMapSnapshot(const std::string& dir, const cv::Mat& disc_map) {
  pictures::WritePngAtomically(dir + "/disc_map.png", disc_map);
}

void WriteSnapshots(const std::string& dir, const grid::OccupancyGrid& grid, const grid::XhMap* map,
                    const std::vector<pictures::TrackMark>& tracks) {
  pictures::WriteGridSnapshots(dir + "/grid.png", dir + "/xhmap.png", grid, map, {}, tracks);
}

}  // namespace xhmap::clients
