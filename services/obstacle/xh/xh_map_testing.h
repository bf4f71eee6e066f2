#ifndef XHMAP_XH_XH_MAP_TESTING_H_
#define XHMAP_XH_XH_MAP_TESTING_H_

// Test support only: XH maps built by hand for the stage tests.

#include <cstdint>

#include "services/obstacle/xh/xh_map.h"

namespace xhmap::xh::testing {

// An empty XH map of 'band_count' bands over a 'width_px' wide image, with
// bins for disparities from 'min_disparity_px' to 'max_disparity_px'.
inline XhMap MakeXhMap(int band_count, double min_disparity_px, double max_disparity_px,
                       int width_px) {
  XhMapOptions o;
  o.band_count = band_count;
  o.min_disparity_px = min_disparity_px;
  o.max_disparity_px = max_disparity_px;
  XhMap map;
  map.Reset(XhMapLayout(o, width_px));
  return map;
}

// Cell (band, bin) of 'map' holds 'count' pixels of mean column 'u' [px]
// and mean disparity 'd' [px].
inline void SetCell(XhMap& map, int band, int bin, std::uint32_t count, double u, double d) {
  const int i = map.layout.Index(band, bin);
  map.counts[i] = count;
  map.column_sum[i] = u * count;
  map.disparity_sum[i] = d * count;
}

}  // namespace xhmap::xh::testing

#endif  // XHMAP_XH_XH_MAP_TESTING_H_
