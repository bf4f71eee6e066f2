#ifndef XHMAP_PICTURES_SNAPSHOTS_H_
#define XHMAP_PICTURES_SNAPSHOTS_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "services/common/grid/occupancy_grid.h"
#include "services/common/grid/xh_map.h"
#include "services/common/pictures/pictures.h"

namespace xhmap::pictures {

// Writes a PNG under a temporary name and renames it to 'path', so that a
// viewer never sees half a file. Throws std::runtime_error naming the file.
void WritePngAtomically(const std::string& path, const cv::Mat& image);

// Writes the grid picture (RenderOccupancyGrid, 6 px cells) to 'grid_path'
// and, when 'map' has cells, the XH-map picture (RenderXhMap) to
// 'xhmap_path', each atomically. Throws std::runtime_error naming the file.
void WriteGridSnapshots(const std::string& grid_path, const std::string& xhmap_path,
                        const grid::OccupancyGrid& grid, const grid::XhMap* map,
                        const std::vector<DetectionMark>& detections = {},
                        const std::vector<TrackMark>& tracks = {});

}  // namespace xhmap::pictures

#endif  // XHMAP_PICTURES_SNAPSHOTS_H_
