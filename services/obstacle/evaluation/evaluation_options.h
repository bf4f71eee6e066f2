#ifndef XHMAP_EVALUATION_EVALUATION_OPTIONS_H_
#define XHMAP_EVALUATION_EVALUATION_OPTIONS_H_

#include <string>

#include "services/common/config/dictionary.h"
#include "services/obstacle/evaluation/frame_evaluation.h"

namespace xhmap::evaluation {

// Reads the evaluation options (see config/kitti/evaluation.yaml):
//   camera:    {focal_px, baseline_m, cx_px, cy_px, pitch_rad}
//   reference: {min_points, tolerance_cells, range_edges_m: [...]}
//   floor:     {from_frame, min_disparity_px, max_disparity_px, level_width_px,
//               min_level_pixels, inlier_threshold_rows, spread_quantile,
//               max_spread_rows, estimate_roll} (xh::CalibrationOptions; all but from_frame
//               optional)
//   plane:     {inlier_distance_m, max_depth_m, iterations, seed}
// Errors are config::ConfigError naming the key path. Unknown keys are left
// for the caller's CheckAllKeysUsed.
EvaluationOptions CreateEvaluationOptions(const config::Dictionary& dictionary);

// LoadFile + CreateEvaluationOptions + CheckAllKeysUsed.
EvaluationOptions LoadEvaluationOptions(const std::string& path);

}  // namespace xhmap::evaluation

#endif  // XHMAP_EVALUATION_EVALUATION_OPTIONS_H_
