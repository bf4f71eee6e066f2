#ifndef XHMAP_CLIENTS_SNAPSHOTS_H_
#define XHMAP_CLIENTS_SNAPSHOTS_H_

#include <string>
#include <vector>

#include "ObstacleArrayPubSubTypes.h"
#include "clients/grid_viewer/grid_text.h"
#include "services/common/grid/occupancy_grid.h"
#include "services/common/grid/xh_map.h"
#include "services/common/pictures/pictures.h"

namespace xhmap::clients {

// The tracks with a finite position and velocity, once for the picture
// (width is the extent along y) and once for the terminal list.
void FromTracksMessage(const xhmap_msgs::msg::dds_::ObstacleArray_& msg,
                       std::vector<pictures::TrackMark>& marks, std::vector<TrackLine>& lines);

// Writes <dir>/grid.png and, when 'map' has cells, <dir>/xhmap.png (each
// replaced atomically, so a viewer never sees half a file). Throws
// std::runtime_error naming the file on failure.
void WriteSnapshots(const std::string& dir, const grid::OccupancyGrid& grid, const grid::XhMap* map,
                    const std::vector<pictures::TrackMark>& tracks = {});

}  // namespace xhmap::clients

#endif  // XHMAP_CLIENTS_SNAPSHOTS_H_
