#ifndef XHMAP_XH_GROUND_PROFILE_H_
#define XHMAP_XH_GROUND_PROFILE_H_

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/floor_removal.h"
#include "services/obstacle/xh/roll_compensation.h"
#include "services/obstacle/xh/xh_types.h"

namespace xhmap::xh {

// A ground that is not flat (ramps up and down, a floor that ends), fitted
// to every frame as a profile of height over depth, seeded and bounded by
// the calibrated floor.
//
// Each sampled pixel (v, d) of the compensated frame is a point at depth
// Z = f B / d and height H above the calibrated floor plane, measured at the
// same depth: H = (v_floor(d) - v) B cos(pitch) / d. The profile is a
// continuous piecewise-linear H(Z) with knots every knot_spacing_m from the
// nearest floor row, where H = 0 (the robot stands on the calibrated floor).
// From the near end outwards, each segment's slope is the one most sampled
// points agree with (each point votes for the slopes that pass within its
// noise of it), limited to the slope limit; then refined by least squares
// on its inliers. A segment with too little support ends the profile: the
// ground is not seen there (a drop-off, a wall, a slope steeper than the
// limit), so rows beyond it have no floor and nothing there is free.
//
// A plane in (Z, H) is a line in v-disparity, so the rows between two
// knots' images get their floor disparity by linear interpolation. The
// band's half-width in disparity is noise_sigmas times the disparity noise
// measured on the floor (a robust std of the floor points' residuals,
// carried from frame to frame), at least min_spread_px.
struct GroundProfileOptions {
  double slope_limit_rad = 0.17453292519943295;  // [rad] 10 deg: steeper ground is an obstacle
  double knot_spacing_m = 0.5;                   // [m] depth between knots
  int column_step = 24;                          // every n-th column is sampled
  int row_step = 2;                              // every n-th row at most is sampled
  int rows_per_segment = 6;                      // rows sampled per segment at most (near rows)
  double noise_sigmas = 3.0;                     // band half-width and fit tolerance, in noise stds
  double min_spread_px = 0.5;                    // [px] least band half-width
  double max_spread_px = 4.0;                    // [px] most band half-width
  double initial_noise_px = 0.3;      // [px] disparity noise assumed before it is measured
  double min_support_fraction = 0.1;  // of a segment's sampled pixels that must lie on it
  int min_support_pixels = 12;        // sampled pixels a segment needs at least
  double max_height_m = 2.0;          // [m] |H| bound of the profile
};

// Throws std::invalid_argument naming the first unusable value.
void ValidateGroundProfileOptions(const GroundProfileOptions& options);

// One frame's profile, for diagnostics and tests.
struct GroundProfileStats {
  bool ok = false;                    // at least one segment was seen
  int segments = 0;                   // segments fitted
  double seen_to_m = 0.0;             // [m] depth where the profile ends
  double noise_px = 0.0;              // disparity noise used for the band [px]
  double max_slope_rad = 0.0;         // steepest fitted segment, signed
  std::vector<double> knot_depth_m;   // [m] Z of each knot, nearest first
  std::vector<double> knot_height_m;  // [m] H of each knot
};

// The camera and floor a frame is seen with.
struct GroundFrame {
  geometry::StereoIntrinsics geometry;
  double pitch_rad = 0.0;
  FloorBand band;  // the calibrated band at the frame's pitch
  bool rotate = false;
  ImageRotation rotation;         // as the XH stage compensates the frame
  int first_row = 0;              // rows above are not used
  double min_disparity_px = 1.0;  // [px] the profile is fitted down to this disparity
};

class GroundProfileEstimator {
 public:
  // Throws std::invalid_argument for options ValidateGroundProfileOptions refuses.
  explicit GroundProfileEstimator(const GroundProfileOptions& options);

  // Fits this frame's profile and writes it as one entry per row of the
  // compensated frame into 'rows'. Rows below the nearest knot keep the
  // calibrated band. 'disparity' is CV_32FC1 or CV_8UC1. Buffers are kept:
  // after the first frame of a size Estimate does not allocate.
  const GroundProfileStats& Estimate(const cv::Mat& disparity, const GroundFrame& frame,
                                     FloorRows& rows);

  const GroundProfileStats& stats() const { return stats_; }
  // The noise the next frame's fit starts from [px].
  double noise_px() const { return noise_px_; }

 private:
  struct Sample {
    float v;         // compensated row
    float d;         // [px]
    float dz;        // [m] Z beyond its segment's start
    float inv_dz;    // [1/m]
    float height_m;  // H
    float tolerance_m;
    int segment;
    int rank;    // of the samples of its segment, in the order collected
    int weight;  // sampled pixels of its row it stands for (same disparity key)
  };
  // What a sample takes from its disparity alone.
  struct DisparityValues {
    double inv_d;        // [1/px]
    double increment_d;  // the floor band's increment times d
    int segment;         // -1: no sample (in byte_values_)
    float dz;
    float inv_dz;
    float tolerance_m;
    double height_bound;  // [m] |H| of samples worth collecting, at most
  };
  // Writes the samples into collected_[0, collected_count_) and counts them
  // per segment into segment_begin_[segment + 1].
  template <typename T>
  void Collect(const cv::Mat& disparity, const GroundFrame& frame, double depth0, double bc,
               double reach, int segments);
  // Orders the collected samples by segment (a counting sort, stable).
  void Bucket(int segments);
  // The slope from the segment's start knot, at height h0, most of segment 'segment' agrees with,
  // and the start height's change 'offset' within [offset_lo, offset_hi];
  // false without samples.
  bool FitSegment(int segment, double h0, double tan_up, double tan_down, double offset_lo,
                  double offset_hi, double previous_slope, double& slope, double& offset,
                  int& inliers);

  GroundProfileOptions options_;
  double noise_px_;
  std::vector<Sample> collected_;  // sized to the most a frame can give
  std::size_t collected_count_ = 0;
  std::vector<Sample> sorted_;      // by segment, nearest first
  std::vector<int> segment_begin_;  // segment k is sorted_[begin[k], begin[k + 1])
  std::vector<int> slope_votes_;
  std::vector<DisparityValues> byte_values_;  // of each 8-bit disparity, this frame
  // Per row, the sample each disparity key became (-1: none); entries of
  // other rows carry an older stamp.
  struct RowKey {
    int stamp = -1;
    int key = 0;
    int sample = -1;
  };
  std::vector<RowKey> row_keys_;
  std::vector<float> residuals_;
  GroundProfileStats stats_;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_GROUND_PROFILE_H_
