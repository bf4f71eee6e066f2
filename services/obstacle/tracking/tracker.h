#ifndef XHMAP_TRACKING_TRACKER_H_
#define XHMAP_TRACKING_TRACKER_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "services/obstacle/tracking/assignment.h"
#include "services/obstacle/tracking/occlusion.h"
#include "services/obstacle/tracking/track_filter.h"
#include "services/obstacle/ukf/sigma_points.h"
#include "services/obstacle/ukf/stereo_models.h"

// Multi-obstacle tracking: one UKF per obstacle (constant velocity, or the
// paper's constant position), fed with the stereo detections of the XH-map
// extraction.
namespace xhmap::tracking {

// One obstacle found in one frame.
struct Detection {
  double u_px = 0.0;     // [px] column of the obstacle's centre
  double d_px = 0.0;     // [px] disparity, > 0
  double width_m = 0.0;  // [m] extent across the optical axis
  double depth_m = 0.0;  // [m] extent along it
  int pixel_count = 0;   // disparity pixels behind it (see min_pixel_fraction)
};

struct TrackerOptions {
  MotionModel motion_model = MotionModel::kConstantVelocity;
  ukf::SigmaPointOptions sigma_points;  // Simon's by default (all weights > 0)
  double disparity_std_px = 0.5;        // [px] measurement noise of d
  double column_std_px = 2.0;           // [px] measurement noise of u
  double acceleration_std_mps2 = 1.0;   // [m/s^2] white-noise acceleration, per axis
  // [m/s^2] the same for a track that coasts (missed while covered): it
  // keeps its velocity, and its spread grows with this instead, so that
  // seconds unseen do not spread it over metres (and over the camera).
  double coasting_acceleration_std_mps2 = 0.1;
  double initial_velocity_std_mps = 1.0;  // [m/s] of a new track, per axis
  // [m / sqrt(s)] constant position: random walk per axis, Q = std^2 dt.
  double position_noise_std_m = 0.05;
  // Squared Mahalanobis distance in (d, u) beyond which a detection cannot
  // belong to a track: chi-square with 2 degrees of freedom, 9.21 = 99%.
  double gate_chi2 = 9.21;
  int confirm_hits = 3;    // M: a track is confirmed after M hits ...
  int confirm_window = 5;  // N: ... within its first N frames (<= 32), else deleted
  int max_misses = 5;      // K: deleted after K frames in a row without a detection
  // A confirmed track missed while a detection covers its predicted columns,
  // nearer (an occluder) or at its depth (two obstacles merged into one
  // group), coasts: it is deleted only after this many misses in a row
  // (>= max_misses), and a detection merged with it starts no new track. A
  // detection holding the predicted centres of two or more confirmed tracks
  // at its depth is theirs merged: it updates none of them (its centroid
  // lies between them), and they coast.
  int max_coasting_misses = 50;
  double size_smoothing = 0.3;  // weight of a new detection's size, in (0, 1]
  // A confirmed track takes no detection with fewer pixels than this
  // fraction of its own (smoothed over its hits like its size), in [0, 0.9]; 0
  // turns the rule off. A sliver of an obstacle (a side face beside a merged
  // group, the last columns at the image's edge) would drag the track's
  // centre and velocity; such a detection inside the track's gate starts no
  // track either. A gradual change (an obstacle coming nearer, hidden bit by
  // bit) follows through the smoothing.
  double min_pixel_fraction = 0.25;
  double min_depth_m = 0.05;  // [m] depth below which the model refuses a state
  int max_tracks = 64;        // detections beyond it start no track
  int max_detections = 128;   // work arrays reserved for this many per frame
  // [s] a frame more than this before the previous one is taken for a
  // clock that jumped back (a restarted source, a replay that loops): every
  // track is dropped and tracking starts again from it. Smaller steps back
  // are refused (kTimeWentBack).
  double reset_after_time_jump_s = 1.0;
};

// Throws std::invalid_argument naming the option and the rule it breaks.
void CheckTrackerOptions(const TrackerOptions& options);

// A track as published, in base_link (REP-103: x forward, y left): x = Z and
// y = -X of the camera's optical frame, origin at the camera. (Mounting
// height and pitch are not applied here.) Under the constant-position model
// the velocity and its covariance are zero.
struct TrackedObstacle {
  std::uint64_t id = 0;  // from 1, monotonic, never reused
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d position_covariance_m2 = Eigen::Matrix2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Matrix2d velocity_covariance_m2ps2 = Eigen::Matrix2d::Zero();
  double width_m = 0.0;        // smoothed
  double depth_m = 0.0;        // smoothed
  int detection_count = 0;     // frames with an associated detection
  int consecutive_misses = 0;  // frames since the last one
  double age_s = 0.0;          // since the first detection
  bool confirmed = false;
  bool coasting = false;  // missed in the last frame while a detection covered it
};

enum class FrameStatus {
  kOk = 0,
  kInvalidTime,    // time not finite
  kTimeWentBack,   // time before the previous frame's
  kInvalidCamera,  // f or B not positive and finite, or cx not finite
};

const char* ToString(FrameStatus status);

// What one Step() did; a frame that is not kOk changed nothing.
struct FrameResult {
  FrameStatus status = FrameStatus::kOk;
  int associated = 0;           // detections used to update a track
  int born = 0;                 // new tentative tracks
  int deleted = 0;              // tracks removed
  int rejected_detections = 0;  // non-finite values, d <= 0 or negative size
  int unassigned_in_gate = 0;   // unassociated, inside a track's gate: no birth
  int unassigned_merged = 0;    // unassociated, merged with a coasting track: no birth
  int merged_detections = 0;    // held two or more confirmed tracks: used by none
  int coasting = 0;             // confirmed tracks missed but covered (see max_coasting_misses)
  int dropped_detections = 0;   // unassociated but no room for a new track
  int filter_failures = 0;      // filter steps refused (see ukf::Status)
  bool reset = false;           // time jumped back: the tracks were dropped first
};

// Tracks obstacles across frames. Each frame: predict every track to the
// frame's time, gate detections by the Mahalanobis distance of (d, u) from
// each track's predicted measurement, assign detections to tracks optimally
// (Hungarian method on the gated squared distances; confirmed tracks first,
// then tentative ones with the rest), update the assigned tracks, count
// misses, start tracks from the detections left over that lie in no track's
// gate, confirm and delete by the M-of-N and K-misses rules.
class Tracker {
 public:
  // Throws std::invalid_argument if the options are unusable.
  explicit Tracker(const TrackerOptions& options = {});

  FrameResult Step(double time_s, const geometry::StereoIntrinsics& camera,
                   const Detection* detections, std::size_t count);
  FrameResult Step(double time_s, const geometry::StereoIntrinsics& camera,
                   const std::vector<Detection>& detections) {
    return Step(time_s, camera, detections.data(), detections.size());
  }

  // Drops every track; the next frame may have any time. Ids go on from
  // where they were (never reused).
  void Reset();

  // Every live track, tentative ones included, in increasing id order.
  const std::vector<TrackedObstacle>& tracks() const { return output_; }
  const TrackerOptions& options() const { return options_; }

 private:
  struct Track {
    std::uint64_t id = 0;
    TrackFilter filter;
    bool predicted = false;     // the filter's predicted measurement is of this frame
    std::uint32_t history = 0;  // bit k: a hit k frames ago
    int frames = 0;             // frames since birth, the birth frame included
    int detection_count = 0;
    int misses = 0;
    double first_time_s = 0.0;
    double width_m = 0.0;
    double depth_m = 0.0;
    double pixels = 0.0;  // smoothed pixel count of its detections
    bool confirmed = false;
    bool coasting = false;  // missed this frame while a detection covered it
    bool remove = false;
  };

  // Assigns the free detections to the confirmed or to the tentative tracks.
  void Assign(const Detection* detections, bool confirmed);
  bool Birth(const Detection& detection, double time_s, const geometry::StereoIntrinsics& camera);
  // Where the track's prediction puts it in this frame's image.
  ImageFootprint PredictedFootprint(const Track& track,
                                    const geometry::StereoIntrinsics& camera) const;
  // How 'detection' covers the predicted track (see CoverOf); with
  // 'centre_only', how it covers the track's centre column.
  Cover CoverOfTrack(const Detection& detection, const Track& track,
                     const geometry::StereoIntrinsics& camera, bool centre_only = false) const;
  void Publish(double time_s);

  TrackerOptions options_;
  ukf::SigmaPointOptions sigma_points_;
  ukf::StereoMeasurementCovariance R_;
  ukf::StereoMeasurementCovariance hidden_R_;  // R of a detection partly hidden
  std::uint64_t next_id_ = 1;
  bool has_time_ = false;
  double last_time_s_ = 0.0;
  std::vector<Track> tracks_;
  std::vector<TrackedObstacle> output_;
  // Per-frame work arrays, kept to avoid allocation.
  std::vector<int> valid_;       // indices of usable detections
  std::vector<char> used_;       // per valid detection: associated
  std::vector<char> gated_;      // per valid detection: inside some track's gate
  std::vector<int> match_;       // per track: valid detection or -1
  std::vector<int> rows_;        // tracks of the current assignment stage
  std::vector<int> cols_;        // valid detections still free in that stage
  std::vector<double> cost_;     // rows_ x cols_
  std::vector<int> assignment_;  // solver output, row -> column or -1
  AssignmentSolver solver_;
};

}  // namespace xhmap::tracking

#endif  // XHMAP_TRACKING_TRACKER_H_
