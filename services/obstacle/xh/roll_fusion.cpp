#include "services/obstacle/xh/roll_fusion.h"

namespace xhmap::xh {

FusedRoll FuseRoll(double imu_roll_rad, const FloorRollEstimate& floor) {
  FusedRoll f;
  f.roll_rad = imu_roll_rad;
  if (!floor.ok) return f;
  f.roll_rad = imu_roll_rad + floor.residual_rad;
  f.residual_rad = floor.residual_rad;
  f.from_floor = true;
  return f;
}

FusedRoll FuseFloorRoll(FloorRollEstimator& estimator, const cv::Mat& disparity,
                        const XhStageParams& params, double imu_roll_rad) {
  if (!params.floor_enabled) return FuseRoll(imu_roll_rad, FloorRollEstimate{});
  if (params.rotate) {
    return FuseRoll(imu_roll_rad,
                    estimator.Estimate(disparity, params.floor, params.rotation, params.first_row));
  }
  // Inside the deadband the stage applies no rotation: the floor's residual
  // is then taken from the calibrated roll (IMU roll minus the angle not
  // applied) and reported against the IMU roll.
  const ImageRotation none =
      RollCompensation(0.0, 0.0, params.rotation.cx_px, params.rotation.cy_px);
  FusedRoll f = FuseRoll(imu_roll_rad - params.rotation.angle_rad,
                         estimator.Estimate(disparity, params.floor, none, params.first_row));
  if (!f.from_floor) return FuseRoll(imu_roll_rad, FloorRollEstimate{});
  f.residual_rad = f.roll_rad - imu_roll_rad;
  return f;
}

}  // namespace xhmap::xh
