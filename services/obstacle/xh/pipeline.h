#ifndef XHMAP_XH_PIPELINE_H_
#define XHMAP_XH_PIPELINE_H_

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/depth_fold.h"
#include "services/obstacle/xh/floor_calibration.h"
#include "services/obstacle/xh/floor_roll.h"
#include "services/obstacle/xh/ground_profile.h"
#include "services/obstacle/xh/obstacle_extraction.h"
#include "services/obstacle/xh/occupancy_grid.h"
#include "services/obstacle/xh/online_ground.h"
#include "services/obstacle/xh/reference_xh_stage.h"
#include "services/obstacle/xh/xh_stage.h"

namespace xhmap::xh {

enum class FloorMode {
  kCalibrated,  // the calibrated band, moved with the measured pitch
  kOnline,      // a v-disparity line fitted to every frame
  kProfile,     // a ground profile fitted to every frame from the calibrated band
  kNone,        // no floor removal (the metric band alone)
};

struct PipelineOptions {
  double camera_height_m = 0.6;  // [m] optical centre above the floor
  XhMapOptions xh_map;
  RollCompensationOptions roll;
  // The residual roll measured on the floor, added to the IMU roll (with a
  // floor band and roll compensation on).
  FloorRollOptions floor_roll;
  FloorMode floor_mode = FloorMode::kCalibrated;
  // kCalibrated and kProfile: the band and the tilt it was measured at. Its roll is the
  // roll compensation's reference in every mode (0 = level).
  FloorCalibration calibration;
  bool pitch_compensation = true;  // move the calibrated band with the pitch
  OnlineGroundOptions online;
  GroundProfileOptions profile;
  HeightBandOptions height_band;
  EvidenceOptions evidence;
  // kProfile: fold the disparity noise's spread of each surface back into
  // it, with the noise the profile measures.
  DepthFoldOptions depth_fold;
  GridOptions grid;
  ExtractionOptions extraction;
  // Run the plain reference stages instead of the fused pass (slow; for
  // checks and pictures).
  bool reference_stages = false;
  // The fused pass's row kernels (see ResolveKernels); tests and benchmarks
  // compare the sets.
  Kernels kernels = Kernels::kBest;
};

// Throws std::invalid_argument naming the first unusable value.
void ValidatePipelineOptions(const PipelineOptions& options);

struct PipelineStats {
  XhStageStats pixels;
  double roll_compensation_rad = 0.0;  // rotation applied (0 when none)
  bool floor_removed = false;          // a floor band was applied
  bool ground_estimated = false;       // kOnline: this frame gave a floor line
  FloorBand floor;                     // the band applied (kProfile: below the profile)
  // kProfile: segments fitted, depth to which the ground was seen [m] and
  // the disparity noise measured on it [px].
  int profile_segments = 0;
  double ground_seen_to_m = 0.0;
  double floor_noise_px = 0.0;
  std::uint64_t folded_pixels = 0;  // moved by the depth fold
  double roll_residual_rad = 0.0;   // [rad] floor residual added to the IMU roll
  bool roll_from_floor = false;     // the roll came from IMU + floor, not the IMU alone
};

struct PipelineResult {
  XhMap xh_map;
  OccupancyGrid grid;
  std::vector<Detection> detections;  // nearest first
  PipelineStats stats;
};

// Runs roll compensation, floor removal, height band, XH-map, occupancy
// grid and obstacle extraction on one disparity frame. All buffers are
// owned here: after the first frame of a size Process does not allocate.
// What the ground profile is given for a frame the XH stage sees with
// 'params' (the band at the frame's pitch, the same compensation and rows;
// fitted down to the XH-map's lowest disparity, at least 0.5 px).
GroundFrame ProfileFrame(const XhStageParams& params, const geometry::StereoIntrinsics& geometry,
                         double pitch_rad);

class Pipeline {
 public:
  // Throws std::invalid_argument for options ValidatePipelineOptions refuses.
  explicit Pipeline(PipelineOptions options);

  // 'disparity' is CV_32FC1 [px] or CV_8UC1 (integer disparities); 0,
  // negative, NaN and Inf are no match. Throws std::invalid_argument for an
  // unusable frame, geometry or tilt. The result stays valid until the next
  // call.
  const PipelineResult& Process(const cv::Mat& disparity,
                                const geometry::StereoIntrinsics& geometry,
                                const geometry::RollPitch& tilt);

  // The XH stage parameters Process uses for a frame of this size, geometry
  // and tilt (in kOnline mode with the last estimated band).
  XhStageParams StageParams(const cv::Size& size, const geometry::StereoIntrinsics& geometry,
                            const geometry::RollPitch& tilt) const;

  const PipelineOptions& options() const { return options_; }
  // The row kernel set the fused pass runs (never kBest).
  Kernels kernels() const { return stage_.kernels(); }
  const PipelineResult& result() const { return result_; }
  // kProfile: the last frame's ground profile.
  const GroundProfileStats& ground_profile() const { return profile_.stats(); }

 private:
  PipelineOptions options_;
  XhStage stage_;
  ReferenceXhStage reference_stage_;
  OnlineGroundEstimator online_;
  bool have_online_band_ = false;
  FloorBand online_band_;
  GroundProfileEstimator profile_;
  FloorRows profile_rows_;
  DepthFolder folder_;
  FloorRollEstimator floor_roll_;
  GridRasterizer rasterizer_;
  ObstacleExtractor extractor_;
  XhMapLayout layout_;
  PipelineResult result_;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_PIPELINE_H_
