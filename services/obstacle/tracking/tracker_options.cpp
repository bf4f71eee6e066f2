#include "services/obstacle/tracking/tracker_options.h"

#include <algorithm>
#include <string>

namespace xhmap::tracking {
namespace {

using config::Dictionary;
using config::Range;

constexpr double kTiny = 1e-12;

ukf::SigmaPointOptions ReadSigmaPoints(const Dictionary& d, const ukf::SigmaPointOptions& base,
                                       MotionModel model) {
  ukf::SigmaPointOptions o = base;
  const std::string scheme =
      d.GetChoice("scheme", ukf::ToString(base.scheme), {"simon", "julier", "merwe"});
  o.scheme = scheme == "simon"    ? ukf::SigmaScheme::kSimon
             : scheme == "julier" ? ukf::SigmaScheme::kJulier
                                  : ukf::SigmaScheme::kMerwe;
  o.alpha = d.GetDouble("alpha", base.alpha, {kTiny, 1.0});
  o.beta = d.GetDouble("beta", base.beta, {0.0, 10.0});
  o.kappa = d.GetDouble("kappa", base.kappa, {-100.0, 100.0});
  const std::string problem = ukf::CheckSigmaPointOptions(o, StateDim(model));
  if (!problem.empty()) throw d.Error("kappa", problem);
  return o;
}

}  // namespace

TrackerOptions CreateTrackerOptions(const Dictionary& d) {
  const TrackerOptions defaults;
  TrackerOptions o;
  o.motion_model = d.GetChoice("motion_model", ToString(defaults.motion_model),
                               {ToString(MotionModel::kConstantVelocity),
                                ToString(MotionModel::kConstantPosition)}) ==
                           ToString(MotionModel::kConstantPosition)
                       ? MotionModel::kConstantPosition
                       : MotionModel::kConstantVelocity;
  if (auto sigma = d.GetOptionalDictionary("sigma_points")) {
    o.sigma_points = ReadSigmaPoints(*sigma, defaults.sigma_points, o.motion_model);
  }
  o.disparity_std_px = d.GetDouble("disparity_std_px", defaults.disparity_std_px, {kTiny, 100.0});
  o.column_std_px = d.GetDouble("column_std_px", defaults.column_std_px, {kTiny, 1000.0});
  o.acceleration_std_mps2 =
      d.GetDouble("acceleration_std_mps2", defaults.acceleration_std_mps2, {kTiny, 100.0});
  o.coasting_acceleration_std_mps2 = d.GetDouble(
      "coasting_acceleration_std_mps2", defaults.coasting_acceleration_std_mps2, {kTiny, 100.0});
  o.initial_velocity_std_mps =
      d.GetDouble("initial_velocity_std_mps", defaults.initial_velocity_std_mps, {kTiny, 100.0});
  o.position_noise_std_m =
      d.GetDouble("position_noise_std_m", defaults.position_noise_std_m, {kTiny, 100.0});
  o.gate_chi2 = d.GetDouble("gate_chi2", defaults.gate_chi2, {kTiny, 1000.0});
  o.confirm_window = d.GetInt("confirm_window", defaults.confirm_window, {1, 32});
  o.confirm_hits = d.GetInt("confirm_hits", defaults.confirm_hits, {1, 32});
  if (o.confirm_hits > o.confirm_window) {
    throw d.Error("confirm_hits",
                  "got " + std::to_string(o.confirm_hits) +
                      ", expected at most confirm_window = " + std::to_string(o.confirm_window));
  }
  o.max_misses = d.GetInt("max_misses", defaults.max_misses, {1, 1000});
  o.max_coasting_misses = d.GetInt(
      "max_coasting_misses", std::max(defaults.max_coasting_misses, o.max_misses), {1, 100000});
  if (o.max_coasting_misses < o.max_misses) {
    throw d.Error("max_coasting_misses",
                  "got " + std::to_string(o.max_coasting_misses) +
                      ", expected at least max_misses = " + std::to_string(o.max_misses));
  }
  o.size_smoothing = d.GetDouble("size_smoothing", defaults.size_smoothing, {kTiny, 1.0});
  o.min_pixel_fraction = d.GetDouble("min_pixel_fraction", defaults.min_pixel_fraction, {0.0, 0.9});
  o.min_depth_m = d.GetDouble("min_depth_m", defaults.min_depth_m, {kTiny, 100.0});
  o.max_tracks = d.GetInt("max_tracks", defaults.max_tracks, {1, 100000});
  o.max_detections = d.GetInt("max_detections", defaults.max_detections, {0, 100000});
  o.reset_after_time_jump_s =
      d.GetDouble("reset_after_time_jump_s", defaults.reset_after_time_jump_s, {1e-3, 1e6});
  CheckTrackerOptions(o);
  return o;
}

}  // namespace xhmap::tracking
