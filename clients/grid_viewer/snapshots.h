#ifndef XHMAP_CLIENTS_SNAPSHOTS_H_
#define XHMAP_CLIENTS_SNAPSHOTS_H_

#include <string>
#include <vector>

#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "XHMapPubSubTypes.h"
#include "clients/grid_viewer/grid_text.h"
#include "services/obstacle/xh/occupancy_grid.h"
#include "services/obstacle/xh/pictures.h"
#include "services/obstacle/xh/xh_map.h"

namespace xhmap::clients {

// Back from the messages to the core types the picture functions draw.
// False when the message is inconsistent (sizes, ranges).
bool FromGridMessage(const nav_msgs::msg::dds_::OccupancyGrid_& msg, xh::OccupancyGrid& out);
bool FromXHMapMessage(const xhmap_msgs::msg::dds_::XHMap_& msg, xh::XhMap& out);
// The tracks with a finite position and velocity, once for the picture
// (width is the extent along y) and once for the terminal list.
void FromTracksMessage(const xhmap_msgs::msg::dds_::ObstacleArray_& msg,
                       std::vector<xh::TrackMark>& marks, std::vector<TrackLine>& lines);

// Writes <dir>/grid.png and, when 'map' has cells, <dir>/xhmap.png (each
// replaced atomically, so a viewer never sees half a file). Throws
// std::runtime_error naming the file on failure.
void WriteSnapshots(const std::string& dir, const xh::OccupancyGrid& grid, const xh::XhMap* map,
                    const std::vector<xh::TrackMark>& tracks = {});

}  // namespace xhmap::clients

#endif  // XHMAP_CLIENTS_SNAPSHOTS_H_
