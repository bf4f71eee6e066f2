#ifndef XHMAP_STEREO_STEREO_MATCHER_H_
#define XHMAP_STEREO_STEREO_MATCHER_H_

#include <optional>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "services/camera/stereo/option_problem.h"

namespace xhmap::stereo {

enum class MatcherAlgorithm {
  kBlockMatching,  // cv::StereoBM
  kSemiGlobal,     // cv::StereoSGBM
};

enum class BmPreFilter {
  kNormalizedResponse,  // cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE
  kXSobel,              // cv::StereoBM::PREFILTER_XSOBEL
};

enum class SgbmMode {
  kSgbm,      // 5 directions, one pass
  kHh,        // full 8-direction dynamic programming (slow, memory hungry)
  kSgbm3Way,  // 3-way variant, fastest
  kHh4,       // 4 directions
};

// Every knob of StereoBM / StereoSGBM. Field names are the configuration keys.
// Disparities are in whole pixels here; the matcher works in 1/16 px.
struct MatcherOptions {
  MatcherAlgorithm algorithm = MatcherAlgorithm::kBlockMatching;
  int min_disparity = 0;          // [px] >= 0 (0 marks "no match" in the output)
  int num_disparities = 64;       // [px] search range, positive multiple of 16
  int block_size = 15;            // [px] odd; BM 5..255, SGBM 1..255
  int uniqueness_ratio = 15;      // [%] 0..100; best cost must win by this margin
  int speckle_window_size = 100;  // [px] largest blob removed as speckle; 0 disables
  int speckle_range_px = 2;       // [px] disparity step that splits two blobs
  int disp12_max_diff_px = 1;     // [px] left-right check tolerance; -1 disables
  int pre_filter_cap = 31;        // BM 1..63; SGBM >= 1 (clips the x-derivative)

  // StereoBM only.
  BmPreFilter pre_filter_type = BmPreFilter::kXSobel;
  int pre_filter_size = 9;     // odd 5..255 (normalized-response window)
  int texture_threshold = 10;  // >= 0; low-texture blocks are left unmatched

  // StereoSGBM only. 0 picks the usual 8 * block_size^2 and 32 * block_size^2.
  int p1 = 0;  // penalty for a disparity change of 1 px between neighbours
  int p2 = 0;  // penalty for larger changes; must exceed p1
  SgbmMode sgbm_mode = SgbmMode::kSgbm;

  // Zero every pixel outside ValidWindow() (SGBM fills part of that border
  // with matches over a truncated search range).
  bool crop_to_valid_window = true;
};

// The first broken rule, or nothing when the options are usable.
std::optional<OptionProblem> FindMatcherOptionsProblem(const MatcherOptions& options);

// P1 and P2 as handed to StereoSGBM (the defaults resolved).
int EffectiveP1(const MatcherOptions& options);
int EffectiveP2(const MatcherOptions& options);

// Range of disparities the matcher can report [px], as DisparityImage states
// it: min = the smallest match it reports, min_disparity or 1/16 when that is
// 0 (so "no match", written as 0, lies below min as stereo_msgs requires),
// max = min_disparity + num_disparities - 1, and step (delta_d) = 1/16.
struct DisparityRange {
  double min_px = 0.0;
  double max_px = 0.0;
  double step_px = 1.0 / 16.0;
};
DisparityRange MatcherDisparityRange(const MatcherOptions& options);

// Region of the left image where every disparity of the range can be searched
// with a whole block: columns [max_d + b, width - b), rows [b, height - b),
// with max_d = min_disparity + num_disparities - 1 and b = block_size / 2
// (the same window as cv::getValidDisparityROI for full-image ROIs). Empty
// when the image is too small.
cv::Rect ValidWindow(cv::Size image_size, const MatcherOptions& options);

// Converts OpenCV's fixed-point disparities (CV_16SC1, 16 * d) to CV_32FC1
// [px]. Values below min_disparity (OpenCV's "no match" is
// 16 * (min_disparity - 1)), zero disparities and, when 'window' is not
// empty, pixels outside it become 0.
void FixedPointToDisparity(const cv::Mat& fixed_point, int min_disparity, cv::Rect window,
                           cv::Mat* disparity);

// StereoBM or StereoSGBM on a rectified grey pair. Reuses its buffers: one
// instance per thread.
class StereoMatcher {
 public:
  // Throws std::invalid_argument naming the field when the options are
  // unusable (see FindMatcherOptionsProblem).
  explicit StereoMatcher(const MatcherOptions& options);

  // 'left' and 'right' are CV_8UC1 of one size, rectified so that a point in
  // the left image at column u appears in the right at u - d. Writes CV_32FC1
  // disparities [px] of the same size, 0 where there is no match. Throws
  // std::invalid_argument for wrong types or sizes, or an image too small for
  // the search range.
  void Compute(const cv::Mat& left, const cv::Mat& right, cv::Mat* disparity);

  const MatcherOptions& options() const { return options_; }

 private:
  MatcherOptions options_;
  cv::Ptr<cv::StereoMatcher> matcher_;
  cv::Mat fixed_point_;
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_STEREO_MATCHER_H_
