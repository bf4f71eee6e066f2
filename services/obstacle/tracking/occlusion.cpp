#include "services/obstacle/tracking/occlusion.h"

#include <cmath>

namespace xhmap::tracking {

Cover CoverOf(const ImageFootprint& detection, const ImageFootprint& track, double focal_px,
              double baseline_m, double depth_slack_m) {
  if (!(detection.d_px > 0.0) || !(track.d_px > 0.0)) return Cover::kNone;
  const double half_widths_px =
      0.5 * (detection.width_m * detection.d_px + track.width_m * track.d_px) / baseline_m;
  if (!(std::abs(detection.u_px - track.u_px) < half_widths_px)) return Cover::kNone;
  const double fb = focal_px * baseline_m;
  const double gap_m = fb / track.d_px - fb / detection.d_px;  // > 0: detection nearer
  const double overlap_m = 0.5 * (detection.depth_m + track.depth_m) + depth_slack_m;
  if (std::abs(gap_m) < overlap_m) return Cover::kSameDepth;
  return gap_m > 0.0 ? Cover::kInFront : Cover::kNone;
}

}  // namespace xhmap::tracking
