#ifndef XHMAP_XH_ROLL_FUSION_H_
#define XHMAP_XH_ROLL_FUSION_H_

#include <opencv2/core.hpp>

#include "services/obstacle/xh/floor_roll.h"
#include "services/obstacle/xh/xh_stage.h"

namespace xhmap::xh {

// The roll a frame is compensated with.
struct FusedRoll {
  double roll_rad = 0.0;      // [rad] IMU roll plus the floor residual, or the IMU roll
  double residual_rad = 0.0;  // [rad] the floor residual added (0 when not from the floor)
  bool from_floor = false;    // the floor gave an estimate
};

// The IMU roll corrected by the floor when the floor estimate is ok; the
// IMU roll unchanged otherwise (the IMU stays the source without a floor).
FusedRoll FuseRoll(double imu_roll_rad, const FloorRollEstimate& floor);

// Estimates the residual roll of 'disparity' about to be processed with
// 'params' (its floor band, rotation and first row) and fuses it with the
// IMU roll the params were made for. Without a floor band the IMU's.
FusedRoll FuseFloorRoll(FloorRollEstimator& estimator, const cv::Mat& disparity,
                        const XhStageParams& params, double imu_roll_rad);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_ROLL_FUSION_H_
