#ifndef XHMAP_GRID_MESSAGES_GRID_MESSAGES_H_
#define XHMAP_GRID_MESSAGES_GRID_MESSAGES_H_

#include "OccupancyGridPubSubTypes.h"
#include "XHMapPubSubTypes.h"
#include "services/common/geometry/stereo_camera.h"
#include "services/common/grid/occupancy_grid.h"
#include "services/common/grid/xh_map.h"

// The one place that knows how the grid and the XH-map travel as messages
// (nav_msgs/OccupancyGrid, xhmap_msgs/XHMap), both ways: the obstacle
// service sends with it, clients read with it.
namespace xhmap::grid {

// Copies the grid into a nav_msgs/OccupancyGrid in header.frame_id, reusing
// the message's buffers. Occupancy probabilities are in [0, 100]; unknown
// is -1. The origin is on the floor plane with a unit orientation.
void ToOccupancyGridMessage(const OccupancyGrid& grid, const std_msgs::msg::dds_::Header_& header,
                            nav_msgs::msg::dds_::OccupancyGrid_& out);

// Back from the message; false (and 'out' unspecified) when it is
// inconsistent: no cells, data not width * height, resolution not > 0.
bool FromOccupancyGridMessage(const nav_msgs::msg::dds_::OccupancyGrid_& msg, OccupancyGrid& out);

// The XH-map counts with their layout (bin edges, band width) and the
// camera that saw them.
void ToXHMapMessage(const XhMap& map, const geometry::StereoIntrinsics& camera,
                    const std_msgs::msg::dds_::Header_& header, xhmap_msgs::msg::dds_::XHMap_& out);

// Back from the message: layout and counts (the message carries no floor
// counts or sums: those stay 0). False when sizes or ranges are
// inconsistent.
bool FromXHMapMessage(const xhmap_msgs::msg::dds_::XHMap_& msg, XhMap& out);

}  // namespace xhmap::grid

#endif  // XHMAP_GRID_MESSAGES_GRID_MESSAGES_H_
