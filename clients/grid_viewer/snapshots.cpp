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

void WriteSnapshots(const std::string& dir, const grid::OccupancyGrid& grid, const grid::XhMap* map,
                    const std::vector<pictures::TrackMark>& tracks) {
  pictures::WriteGridSnapshots(dir + "/grid.png", dir + "/xhmap.png", grid, map, {}, tracks);
}

}  // namespace xhmap::clients
