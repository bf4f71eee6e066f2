#ifndef XHMAP_CLIENTS_SNAPSHOTS_H_
#define XHMAP_CLIENTS_SNAPSHOTS_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ImagePubSubTypes.h"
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

// The pixels of a mono8 sensor_msgs/Image (the obstacle service's disc
// map), copied into 'out'; false, leaving 'out' alone, for another
// encoding, an empty image, or a step or data size that does not match.
bool FromMonoImageMessage(const sensor_msgs::msg::dds_::Image_& msg, cv::Mat& out);

// Writes <dir>/disc_map.png atomically. Throws std::runtime_error naming
// the file on failure.
void WriteDiscMapSnapshot(const std::string& dir, const cv::Mat& disc_map);

}  // namespace xhmap::clients

#endif  // XHMAP_CLIENTS_SNAPSHOTS_H_
