#ifndef XHMAP_XH_STAGE_PICTURES_H_
#define XHMAP_XH_STAGE_PICTURES_H_

#include <vector>

#include <opencv2/core.hpp>

#include "services/common/pictures/pictures.h"
#include "services/obstacle/xh/floor_calibration.h"
#include "services/obstacle/xh/obstacle_extraction.h"
#include "services/obstacle/xh/reference_xh_stage.h"
#include "services/obstacle/xh/xh_stage.h"

// Pictures of the core's intermediate stages, in the look of
// services/common/pictures (which draws the grid and the XH-map).
namespace xhmap::xh {

// The detections as the grid picture marks them.
std::vector<pictures::DetectionMark> DetectionMarks(const std::vector<Detection>& detections);

// The compensated disparity in colour (near = red) with the removed floor
// in magenta, pixels removed by the metric band light grey, and the skipped
// top rows darkened. Needs the images of a ReferenceXhStage run.
cv::Mat RenderFloorOverlay(const ReferenceXhStage& stage, const XhStageParams& params,
                           double max_disparity_px);

// The v-disparity image (rows x levels, log counts) with the level peaks
// (inliers green, outliers red), the fitted line and its band.
cv::Mat RenderVDisparity(const VDisparity& vdisparity, const CalibrationResult& result,
                         int level_px = 4);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_STAGE_PICTURES_H_
