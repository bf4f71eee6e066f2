#include "services/obstacle/xh/pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "services/obstacle/xh/roll_fusion.h"

namespace xhmap::xh {
namespace {

constexpr double kMaxTiltRad = 1.0;  // [rad] beyond this the floor model means nothing

PipelineOptions Validated(PipelineOptions o) {
  ValidatePipelineOptions(o);
  return o;
}

}  // namespace

void ValidatePipelineOptions(const PipelineOptions& o) {
  if (!(std::isfinite(o.camera_height_m) && o.camera_height_m > 0.0)) {
    throw std::invalid_argument("pipeline: camera_height_m must be > 0");
  }
  ValidateXhMapOptions(o.xh_map);
  if (!(std::isfinite(o.roll.deadband_rad) && o.roll.deadband_rad >= 0.0)) {
    throw std::invalid_argument("pipeline: roll deadband_rad must be >= 0");
  }
  if (o.floor_mode == FloorMode::kCalibrated || o.floor_mode == FloorMode::kProfile) {
    ValidateFloorBand(o.calibration.band);
  }
  if (!(std::isfinite(o.calibration.roll_rad) && std::isfinite(o.calibration.pitch_rad))) {
    throw std::invalid_argument("pipeline: calibration roll and pitch must be finite");
  }
  ValidateFloorRollOptions(o.floor_roll);
  ValidateOnlineGroundOptions(o.online);
  ValidateGroundProfileOptions(o.profile);
  ValidateDepthFoldOptions(o.depth_fold);
  ValidateHeightBandOptions(o.height_band);
  ValidateEvidenceOptions(o.evidence);
  ValidateGridOptions(o.grid);
  ValidateExtractionOptions(o.extraction);
}

Pipeline::Pipeline(PipelineOptions options)
    : options_(Validated(std::move(options))),
      stage_(options_.kernels),
      online_(options_.online),
      profile_(options_.profile),
      folder_(options_.depth_fold),
      floor_roll_(options_.floor_roll),
      rasterizer_(options_.grid, options_.evidence),
      extractor_(options_.extraction, options_.evidence) {
  result_.detections.reserve(64);
}

XhStageParams Pipeline::StageParams(const cv::Size& size,
                                    const geometry::StereoIntrinsics& geometry,
                                    const geometry::RollPitch& tilt) const {
  XhStageParams p;
  p.layout =
      (layout_.image_width() == size.width) ? layout_ : XhMapLayout(options_.xh_map, size.width);
  switch (options_.floor_mode) {
    case FloorMode::kCalibrated:
    case FloorMode::kProfile:
      p.floor_enabled = true;
      p.floor = options_.pitch_compensation
                    ? FloorBandAtPitch(options_.calibration.band, options_.calibration.pitch_rad,
                                       tilt.pitch_rad, geometry.focal_px)
                    : options_.calibration.band;
      if (options_.floor_mode == FloorMode::kProfile && profile_rows_.rows() == size.height) {
        p.floor_rows = &profile_rows_;
      }
      break;
    case FloorMode::kOnline:
      p.floor_enabled = have_online_band_;
      p.floor = online_band_;
      break;
    case FloorMode::kNone:
      p.floor_enabled = false;
      break;
  }
  p.metric =
      MakeMetricBand(options_.height_band, geometry, options_.camera_height_m, tilt.pitch_rad);
  p.first_row = FirstUsedRow(options_.height_band.top_fraction, size.height);
  const double angle = tilt.roll_rad - options_.calibration.roll_rad;
  p.rotate = options_.roll.enabled && std::abs(angle) > options_.roll.deadband_rad;
  p.rotation = RollCompensation(tilt.roll_rad, options_.calibration.roll_rad, geometry.cx_px,
                                geometry.cy_px);
  return p;
}

GroundFrame ProfileFrame(const XhStageParams& params, const geometry::StereoIntrinsics& geometry,
                         double pitch_rad) {
  GroundFrame frame;
  frame.geometry = geometry;
  frame.pitch_rad = pitch_rad;
  frame.band = params.floor;
  frame.rotate = params.rotate;
  frame.rotation = params.rotation;
  frame.first_row = params.first_row;
  frame.min_disparity_px = std::max(0.5, static_cast<double>(params.layout.RangeLow()));
  return frame;
}

const PipelineResult& Pipeline::Process(const cv::Mat& disparity,
                                        const geometry::StereoIntrinsics& geometry,
                                        const geometry::RollPitch& tilt) {
  if (disparity.empty() || (disparity.type() != CV_32FC1 && disparity.type() != CV_8UC1)) {
    throw std::invalid_argument(
        "pipeline: disparity must be a non-empty CV_32FC1 or CV_8UC1 image");
  }
  if (!IsValid(geometry)) {
    throw std::invalid_argument("pipeline: focal length and baseline must be positive and finite");
  }
  if (!(std::abs(tilt.roll_rad) < kMaxTiltRad && std::abs(tilt.pitch_rad) < kMaxTiltRad)) {
    throw std::invalid_argument("pipeline: roll and pitch must be finite and below 1 rad");
  }
  if (!(std::abs(tilt.roll_rad - options_.calibration.roll_rad) < kMaxTiltRad)) {
    throw std::invalid_argument("pipeline: roll differs from the calibrated roll by 1 rad or more");
  }
  if (layout_.image_width() != disparity.cols) {
    layout_ = XhMapLayout(options_.xh_map, disparity.cols);
  }
  bool estimated = false;
  if (options_.floor_mode == FloorMode::kOnline) {
    FloorBand band;
    estimated = online_.Estimate(disparity, band);
    if (estimated) {
      online_band_ = band;
      have_online_band_ = true;
    }
  }
  XhStageParams params = StageParams(disparity.size(), geometry, tilt);
  FusedRoll roll;
  if (options_.floor_roll.enabled && options_.roll.enabled && params.floor_enabled) {
    roll = FuseFloorRoll(floor_roll_, disparity, params, tilt.roll_rad);
    if (roll.from_floor) {
      params = StageParams(disparity.size(), geometry, {roll.roll_rad, tilt.pitch_rad});
    }
  }
  result_.stats.roll_residual_rad = roll.residual_rad;
  result_.stats.roll_from_floor = roll.from_floor;
  if (options_.floor_mode == FloorMode::kProfile) {
    const GroundProfileStats& ground =
        profile_.Estimate(disparity, ProfileFrame(params, geometry, tilt.pitch_rad), profile_rows_);
    params.floor_rows = &profile_rows_;
    result_.stats.profile_segments = ground.segments;
    result_.stats.ground_seen_to_m = ground.seen_to_m;
    result_.stats.floor_noise_px = ground.noise_px;
  }
  if (options_.reference_stages) {
    reference_stage_.Run(disparity, params, result_.xh_map, result_.stats.pixels);
  } else {
    stage_.Run(disparity, params, result_.xh_map, result_.stats.pixels);
  }
  result_.stats.roll_compensation_rad =
      params.rotate && !IsIdentity(params.rotation, disparity.cols, disparity.rows)
          ? params.rotation.angle_rad
          : 0.0;
  result_.stats.floor_removed = params.floor_enabled;
  result_.stats.ground_estimated = estimated;
  result_.stats.floor = params.floor;
  result_.stats.folded_pixels = options_.floor_mode == FloorMode::kProfile
                                    ? folder_.Fold(result_.stats.floor_noise_px, result_.xh_map)
                                    : 0;

  GroundProjection projection;
  projection.geometry = geometry;
  projection.camera_height_m = options_.camera_height_m;
  projection.pitch_rad = tilt.pitch_rad;
  // kProfile: nothing is free past where the ground profile saw the floor.
  rasterizer_.Rasterize(result_.xh_map, projection, result_.grid,
                        options_.floor_mode == FloorMode::kProfile
                            ? result_.stats.ground_seen_to_m
                            : std::numeric_limits<double>::infinity());
  extractor_.Extract(result_.xh_map, projection, result_.detections);
  return result_;
}

}  // namespace xhmap::xh
