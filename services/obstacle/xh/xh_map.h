#ifndef XHMAP_XH_XH_MAP_H_
#define XHMAP_XH_XH_MAP_H_

#include <opencv2/core.hpp>

#include "services/common/grid/xh_map.h"

namespace xhmap::xh {

// The XH-map data types are shared with clients.
using grid::ValidateXhMapOptions;
using grid::XhMap;
using grid::XhMapLayout;
using grid::XhMapOptions;

// Reference histogram: adds every pixel of 'disparity' (CV_32FC1 or CV_8UC1)
// in rows [first_row, rows) whose disparity lies in the layout's range to
// 'map'. Removed pixels must already be 0. 'map' must have been Reset.
void AccumulateXhMap(const cv::Mat& disparity, int first_row, XhMap& map);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_XH_MAP_H_
