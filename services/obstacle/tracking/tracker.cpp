#include "services/obstacle/tracking/tracker.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <stdexcept>
#include <string>

namespace xhmap::tracking {
namespace {

// Larger than any sum of gated costs, so the assignment first maximises the
// number of gated pairs.
double ForbiddenCost(double gate, int n) { return 1e3 * (gate + 1.0) * (n + 1); }

bool IsUsable(const Detection& d) {
  return std::isfinite(d.u_px) && std::isfinite(d.d_px) && d.d_px > 0.0 &&
         std::isfinite(d.width_m) && d.width_m >= 0.0 && std::isfinite(d.depth_m) &&
         d.depth_m >= 0.0;
}

void Require(bool ok, const char* option, const std::string& rule) {
  if (!ok) throw std::invalid_argument(std::string("tracker option ") + option + ": " + rule);
}

// base_link (x, y) from optical (X, Z): x = Z, y = -X.
const Eigen::Matrix2d& OpticalToBase() {
  static const Eigen::Matrix2d t = (Eigen::Matrix2d() << 0.0, 1.0, -1.0, 0.0).finished();
  return t;
}

// The most a track's depth uncertainty widens "at the same depth" [m].
constexpr double kMaxDepthSlackM = 0.3;
// A detection partly hidden by a nearer one: its column's noise is this
// many times column_std_px (the visible part's centre follows the edge).
constexpr double kHiddenColumnStdFactor = 5.0;

}  // namespace

void CheckTrackerOptions(const TrackerOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const std::string sigma = ukf::CheckSigmaPointOptions(o.sigma_points, StateDim(o.motion_model));
  Require(sigma.empty(), "sigma_points", sigma);
  Require(positive(o.disparity_std_px), "disparity_std_px", "must be > 0");
  Require(positive(o.column_std_px), "column_std_px", "must be > 0");
  Require(positive(o.acceleration_std_mps2), "acceleration_std_mps2", "must be > 0");
  Require(positive(o.coasting_acceleration_std_mps2), "coasting_acceleration_std_mps2",
          "must be > 0");
  Require(positive(o.initial_velocity_std_mps), "initial_velocity_std_mps", "must be > 0");
  Require(positive(o.position_noise_std_m), "position_noise_std_m", "must be > 0");
  Require(positive(o.gate_chi2), "gate_chi2", "must be > 0");
  Require(o.confirm_window >= 1 && o.confirm_window <= 32, "confirm_window", "must be in [1, 32]");
  Require(o.confirm_hits >= 1 && o.confirm_hits <= o.confirm_window, "confirm_hits",
          "must be in [1, confirm_window]");
  Require(o.max_misses >= 1, "max_misses", "must be >= 1");
  Require(o.max_coasting_misses >= o.max_misses, "max_coasting_misses", "must be >= max_misses");
  Require(std::isfinite(o.size_smoothing) && o.size_smoothing > 0.0 && o.size_smoothing <= 1.0,
          "size_smoothing", "must be in (0, 1]");
  Require(std::isfinite(o.min_pixel_fraction) && o.min_pixel_fraction >= 0.0 &&
              o.min_pixel_fraction <= 0.9,
          "min_pixel_fraction", "must be in [0, 0.9]");
  Require(positive(o.min_depth_m), "min_depth_m", "must be > 0");
  Require(o.max_tracks >= 1, "max_tracks", "must be >= 1");
  Require(o.max_detections >= 0, "max_detections", "must be >= 0");
  Require(positive(o.reset_after_time_jump_s), "reset_after_time_jump_s", "must be > 0");
}

void Tracker::Reset() {
  tracks_.clear();
  output_.clear();
  has_time_ = false;
  last_time_s_ = 0.0;
}

const char* ToString(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kInvalidTime:
      return "time not finite";
    case FrameStatus::kTimeWentBack:
      return "time before the previous frame";
    case FrameStatus::kInvalidCamera:
      return "invalid camera parameters";
  }
  return "unknown";
}

Tracker::Tracker(const TrackerOptions& options) : options_(options) {
  CheckTrackerOptions(options_);
  sigma_points_ = options_.sigma_points;
  hidden_R_ = Eigen::Vector2d(options_.disparity_std_px * options_.disparity_std_px,
                              std::pow(kHiddenColumnStdFactor * options_.column_std_px, 2))
                  .asDiagonal();
  R_ = Eigen::Vector2d(options_.disparity_std_px * options_.disparity_std_px,
                       options_.column_std_px * options_.column_std_px)
           .asDiagonal();
  const std::size_t tracks = static_cast<std::size_t>(options_.max_tracks);
  const std::size_t detections = static_cast<std::size_t>(options_.max_detections);
  tracks_.reserve(tracks);
  output_.reserve(tracks);
  valid_.reserve(detections);
  used_.reserve(detections);
  gated_.reserve(detections);
  rows_.reserve(tracks);
  cols_.reserve(detections);
  match_.reserve(tracks);
  cost_.reserve(tracks * detections);
  assignment_.reserve(std::max(tracks, detections));
  solver_.Reserve(options_.max_tracks, options_.max_detections);
}

FrameResult Tracker::Step(double time_s, const geometry::StereoIntrinsics& camera,
                          const Detection* detections, std::size_t count) {
  FrameResult result;
  if (!std::isfinite(time_s)) {
    result.status = FrameStatus::kInvalidTime;
    return result;
  }
  if (!geometry::IsValid(camera)) {
    result.status = FrameStatus::kInvalidCamera;
    return result;
  }
  if (has_time_ && time_s < last_time_s_) {
    if (last_time_s_ - time_s <= options_.reset_after_time_jump_s) {
      result.status = FrameStatus::kTimeWentBack;
      return result;
    }
    Reset();
    result.reset = true;
  }
  const double dt = has_time_ ? time_s - last_time_s_ : 0.0;
  has_time_ = true;
  last_time_s_ = time_s;

  // Time update and predicted measurements.
  ProcessNoise noise;
  noise.position_std_m = options_.position_noise_std_m;
  for (Track& t : tracks_) {
    t.predicted = false;
    noise.acceleration_std_mps2 =
        t.coasting ? options_.coasting_acceleration_std_mps2 : options_.acceleration_std_mps2;
    if (t.filter.Predict(dt, noise) != ukf::Status::kOk) {
      ++result.filter_failures;
      t.remove = true;
      continue;
    }
    if (t.filter.PredictMeasurement(camera, options_.min_depth_m, R_) == ukf::Status::kOk) {
      t.predicted = true;
    } else {
      ++result.filter_failures;
    }
  }

  valid_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    if (IsUsable(detections[i])) {
      valid_.push_back(static_cast<int>(i));
    } else {
      ++result.rejected_detections;
    }
  }
  used_.assign(valid_.size(), 0);
  gated_.assign(valid_.size(), 0);

  // A detection holding one confirmed track's centre and reaching into
  // another's columns, both at its depth: merged, used by none.
  for (std::size_t c = 0; c < valid_.size(); ++c) {
    int centres = 0;
    int reached = 0;
    for (const Track& t : tracks_) {
      if (t.remove || !t.predicted || !t.confirmed) continue;
      const Detection& d = detections[valid_[c]];
      if (CoverOfTrack(d, t, camera) != Cover::kSameDepth) continue;
      ++reached;
      if (CoverOfTrack(d, t, camera, /*centre_only=*/true) == Cover::kSameDepth) ++centres;
    }
    if (centres >= 1 && reached >= 2) {
      used_[c] = 1;
      ++result.merged_detections;
    }
  }

  // Confirmed tracks take their detections first; tentative tracks share
  // what is left, so a young duplicate cannot starve an established track.
  const int rows = static_cast<int>(tracks_.size());
  match_.assign(tracks_.size(), -1);
  Assign(detections, /*confirmed=*/true);
  Assign(detections, /*confirmed=*/false);

  // Measurement updates and bookkeeping.
  const std::uint32_t window_mask =
      options_.confirm_window >= 32 ? 0xffffffffu : ((1u << options_.confirm_window) - 1u);
  for (int r = 0; r < rows; ++r) {
    Track& t = tracks_[r];
    if (t.remove) continue;
    const int c = match_[r];
    bool hit = false;
    if (c >= 0) {
      const Detection& d = detections[valid_[c]];
      // Partly hidden by a nearer detection, the obstacle's centre column
      // moves with the occluder's edge: trust the column less.
      const bool hidden = std::any_of(valid_.begin(), valid_.end(), [&](int v) {
        return v != valid_[c] && CoverOfTrack(detections[v], t, camera) == Cover::kInFront;
      });
      if (hidden && t.filter.PredictMeasurement(camera, options_.min_depth_m, hidden_R_) !=
                        ukf::Status::kOk) {
        ++result.filter_failures;
      } else if (t.filter.Update(ukf::StereoMeasurement(d.d_px, d.u_px)) == ukf::Status::kOk) {
        hit = true;
        ++result.associated;
        const double a = options_.size_smoothing;
        t.width_m += a * (d.width_m - t.width_m);
        t.depth_m += a * (d.depth_m - t.depth_m);
        t.pixels += a * (d.pixel_count - t.pixels);
      } else {
        ++result.filter_failures;
      }
    }
    t.history = ((t.history << 1) | (hit ? 1u : 0u)) & window_mask;
    ++t.frames;
    if (hit) {
      ++t.detection_count;
      t.misses = 0;
    } else {
      ++t.misses;
    }
    if (!t.confirmed &&
        static_cast<int>(std::bitset<32>(t.history).count()) >= options_.confirm_hits) {
      t.confirmed = true;
    }
    t.coasting = false;
    if (!hit && t.confirmed && t.predicted) {
      for (int v : valid_) {
        if (CoverOfTrack(detections[v], t, camera) != Cover::kNone) {
          t.coasting = true;
          ++result.coasting;
          break;
        }
      }
    }
    const int miss_limit = t.coasting ? options_.max_coasting_misses : options_.max_misses;
    if (t.misses >= miss_limit || (!t.confirmed && t.frames >= options_.confirm_window)) {
      t.remove = true;
    }
  }
  const auto removed =
      std::remove_if(tracks_.begin(), tracks_.end(), [](const Track& t) { return t.remove; });
  result.deleted = static_cast<int>(tracks_.end() - removed);
  tracks_.erase(removed, tracks_.end());

  // Births from the detections no track took and no track's gate holds.
  for (std::size_t c = 0; c < valid_.size(); ++c) {
    if (used_[c]) continue;
    if (gated_[c]) {
      ++result.unassigned_in_gate;
      continue;
    }
    const Detection& d = detections[valid_[c]];
    const bool merged = std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) {
      return t.coasting && CoverOfTrack(d, t, camera) == Cover::kSameDepth;
    });
    if (merged) {
      ++result.unassigned_merged;
      continue;
    }
    if (static_cast<int>(tracks_.size()) >= options_.max_tracks) {
      ++result.dropped_detections;
      continue;
    }
    if (Birth(d, time_s, camera)) {
      ++result.born;
    } else {
      ++result.filter_failures;
    }
  }
  Publish(time_s);
  return result;
}

void Tracker::Assign(const Detection* detections, bool confirmed) {
  rows_.clear();
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    const Track& t = tracks_[r];
    if (!t.remove && t.predicted && t.confirmed == confirmed) rows_.push_back(static_cast<int>(r));
  }
  cols_.clear();
  for (std::size_t c = 0; c < valid_.size(); ++c) {
    if (!used_[c]) cols_.push_back(static_cast<int>(c));
  }
  const int rows = static_cast<int>(rows_.size());
  const int cols = static_cast<int>(cols_.size());
  if (rows == 0 || cols == 0) return;
  const double gate = options_.gate_chi2;
  const double forbidden = ForbiddenCost(gate, std::max(rows, cols));
  cost_.assign(static_cast<std::size_t>(rows) * cols, forbidden);
  for (int i = 0; i < rows; ++i) {
    const Track& t = tracks_[rows_[i]];
    const double min_pixels = confirmed ? options_.min_pixel_fraction * t.pixels : 0.0;
    for (int j = 0; j < cols; ++j) {
      const Detection& d = detections[valid_[cols_[j]]];
      const double m2 = t.filter.MahalanobisSquared(ukf::StereoMeasurement(d.d_px, d.u_px));
      if (m2 > gate) continue;
      gated_[cols_[j]] = 1;
      if (d.pixel_count >= min_pixels) cost_[static_cast<std::size_t>(i) * cols + j] = m2;
    }
  }
  solver_.Solve(cost_, rows, cols, &assignment_);
  for (int i = 0; i < rows; ++i) {
    const int j = assignment_[i];
    if (j < 0 || cost_[static_cast<std::size_t>(i) * cols + j] > gate) continue;
    match_[rows_[i]] = cols_[j];
    used_[cols_[j]] = 1;
  }
}

bool Tracker::Birth(const Detection& d, double time_s, const geometry::StereoIntrinsics& camera) {
  ukf::StereoPoint p;
  if (!ukf::Triangulate(camera, ukf::StereoMeasurement(d.d_px, d.u_px), R_, &p)) return false;
  if (!(p.z_m >= options_.min_depth_m)) return false;
  Track t;
  t.filter = TrackFilter(options_.motion_model, sigma_points_);
  if (t.filter.Reset(p, options_.initial_velocity_std_mps) != ukf::Status::kOk) return false;
  t.id = next_id_++;
  t.history = 1;
  t.frames = 1;
  t.detection_count = 1;
  t.first_time_s = time_s;
  t.width_m = d.width_m;
  t.depth_m = d.depth_m;
  t.pixels = d.pixel_count;
  t.confirmed = options_.confirm_hits <= 1;
  tracks_.push_back(t);
  return true;
}

ImageFootprint Tracker::PredictedFootprint(const Track& t,
                                           const geometry::StereoIntrinsics& camera) const {
  // The predicted state's centre seen by the camera, not the unscented mean
  // of the measurement: a track that coasts for seconds has a spread of
  // metres in depth, and the mean of d = f B / Z over it lies far nearer
  // than the centre (and u with it).
  const Eigen::Vector2d xz = t.filter.position_xz_m();
  ukf::ConstantPositionMeasurement h;  // the stereo model of a [Z, X] state
  h.camera = camera;
  h.min_depth_m = options_.min_depth_m;
  ukf::StereoMeasurement centre;
  if (!h(Eigen::Vector2d(xz.y(), xz.x()), &centre)) centre = t.filter.predicted_measurement();
  ImageFootprint f;
  f.d_px = centre[0];
  f.u_px = centre[1];
  f.width_m = t.width_m;
  f.depth_m = t.depth_m;
  return f;
}

Cover Tracker::CoverOfTrack(const Detection& d, const Track& t,
                            const geometry::StereoIntrinsics& camera, bool centre_only) const {
  ImageFootprint track = PredictedFootprint(t, camera);
  if (centre_only) track.width_m = 0.0;
  // Three standard deviations of the predicted depth (sigma_Z = Z^2 / (f B)
  // sigma_d), at most kMaxDepthSlackM: a long coasting track's spread would
  // otherwise put it at every depth.
  const double fb = camera.focal_px * camera.baseline_m;
  const double z = fb / track.d_px;
  const double slack_m =
      std::min(kMaxDepthSlackM,
               3.0 * z * z / fb * std::sqrt(std::max(t.filter.predicted_covariance()(0, 0), 0.0)));
  return CoverOf({d.u_px, d.d_px, d.width_m, d.depth_m}, track, camera.focal_px, camera.baseline_m,
                 slack_m);
}

void Tracker::Publish(double time_s) {
  output_.clear();
  const Eigen::Matrix2d& T = OpticalToBase();
  for (const Track& t : tracks_) {
    TrackedObstacle o;
    o.id = t.id;
    o.position_m = T * t.filter.position_xz_m();
    o.position_covariance_m2 = T * t.filter.position_covariance_xz_m2() * T.transpose();
    o.velocity_mps = T * t.filter.velocity_xz_mps();
    o.velocity_covariance_m2ps2 = T * t.filter.velocity_covariance_xz_m2ps2() * T.transpose();
    o.width_m = t.width_m;
    o.depth_m = t.depth_m;
    o.detection_count = t.detection_count;
    o.consecutive_misses = t.misses;
    o.age_s = time_s - t.first_time_s;
    o.confirmed = t.confirmed;
    o.coasting = t.coasting;
    output_.push_back(o);
  }
}

}  // namespace xhmap::tracking
