#ifndef XHMAP_XH_REFERENCE_XH_STAGE_H_
#define XHMAP_XH_REFERENCE_XH_STAGE_H_

#include <opencv2/core.hpp>

#include "services/obstacle/xh/xh_map.h"
#include "services/obstacle/xh/xh_stage.h"

namespace xhmap::xh {

// Reference implementation of the same stage, one plain pass per step:
// CompensateRoll, RemoveFloor, ApplyHeightBand, AccumulateXhMap. The
// buffers live in the object; it exists to check XhStage against.
class ReferenceXhStage {
 public:
  void Run(const cv::Mat& disparity, const XhStageParams& params, XhMap& map, XhStageStats& stats);

  // Images of the last Run: compensated input, floor mask, band mask,
  // and the disparities that were histogrammed.
  const cv::Mat& compensated() const { return compensated_; }
  const cv::Mat& floor_removed_mask() const { return floor_mask_; }
  const cv::Mat& band_removed_mask() const { return band_mask_; }
  const cv::Mat& kept() const { return kept_; }

 private:
  cv::Mat compensated_;
  cv::Mat no_floor_;
  cv::Mat kept_;
  cv::Mat floor_mask_;
  cv::Mat band_mask_;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_REFERENCE_XH_STAGE_H_
