#include "services/common/pictures/snapshots.h"

#include <cstdio>
#include <stdexcept>

namespace xhmap::pictures {

void WritePngAtomically(const std::string& path, const cv::Mat& image) {
  const std::string part = path + ".part.png";
  WritePng(part, image);
  if (std::rename(part.c_str(), path.c_str()) != 0) {
    std::remove(part.c_str());
    throw std::runtime_error("cannot replace " + path);
  }
}

void WriteGridSnapshots(const std::string& grid_path, const std::string& xhmap_path,
                        const grid::OccupancyGrid& grid, const grid::XhMap* map,
                        const std::vector<DetectionMark>& detections,
                        const std::vector<TrackMark>& tracks) {
  WritePngAtomically(grid_path, RenderOccupancyGrid(grid, detections, 6, tracks));
  if (map != nullptr && map->layout.cells() > 0) {
    WritePngAtomically(xhmap_path, RenderXhMap(*map));
  }
}

}  // namespace xhmap::pictures
