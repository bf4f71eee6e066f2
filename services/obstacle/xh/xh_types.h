#ifndef XHMAP_XH_XH_TYPES_H_
#define XHMAP_XH_XH_TYPES_H_

#include <limits>

#include "services/common/geometry/roll_pitch.h"
#include "services/common/geometry/stereo_camera.h"

namespace xhmap::xh {

// Closed interval of disparities [px]; empty when lo > hi.
struct DisparityInterval {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();

  static DisparityInterval All() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  static DisparityInterval Empty() { return {}; }
  bool empty() const { return !(lo <= hi); }
  bool Contains(double d) const { return d >= lo && d <= hi; }
};

inline DisparityInterval Intersect(const DisparityInterval& a, const DisparityInterval& b) {
  return {a.lo > b.lo ? a.lo : b.lo, a.hi < b.hi ? a.hi : b.hi};
}

}  // namespace xhmap::xh

#endif  // XHMAP_XH_XH_TYPES_H_
