#ifndef XHMAP_TRACKING_TRACKER_OPTIONS_H_
#define XHMAP_TRACKING_TRACKER_OPTIONS_H_

#include "services/common/config/dictionary.h"
#include "services/obstacle/tracking/tracker.h"

namespace xhmap::tracking {

// Reads tracker options from 'd' (e.g. the 'tracking:' section of the
// obstacle service's file). Every key is optional and keeps the
// TrackerOptions default when absent:
//   motion_model: constant_velocity | constant_position
//   sigma_points: {scheme: simon|julier|merwe, alpha, beta, kappa}
//   disparity_std_px, column_std_px, acceleration_std_mps2,
//   initial_velocity_std_mps, position_noise_std_m, gate_chi2, confirm_hits, confirm_window,
//   max_misses, max_coasting_misses, size_smoothing, min_pixel_fraction, min_depth_m,
//   max_tracks, max_detections, reset_after_time_jump_s
// Throws config::ConfigError naming the key path, the value and the rule.
// Unknown keys are reported by the root's CheckAllKeysUsed().
TrackerOptions CreateTrackerOptions(const config::Dictionary& d);

}  // namespace xhmap::tracking

#endif  // XHMAP_TRACKING_TRACKER_OPTIONS_H_
