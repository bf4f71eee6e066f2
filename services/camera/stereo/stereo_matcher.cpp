#include "services/camera/stereo/stereo_matcher.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace xhmap::stereo {
namespace {

constexpr int kFixedPointScale = 16;  // OpenCV's disparities are 16 * d

OptionProblem Problem(const std::string& key, const std::string& problem) {
  return OptionProblem{key, problem};
}

std::string Got(int value) { return "got " + std::to_string(value) + ", "; }

int ToOpenCv(BmPreFilter f) {
  return f == BmPreFilter::kNormalizedResponse ? cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE
                                               : cv::StereoBM::PREFILTER_XSOBEL;
}

int ToOpenCv(SgbmMode m) {
  switch (m) {
    case SgbmMode::kHh:
      return cv::StereoSGBM::MODE_HH;
    case SgbmMode::kSgbm3Way:
      return cv::StereoSGBM::MODE_SGBM_3WAY;
    case SgbmMode::kHh4:
      return cv::StereoSGBM::MODE_HH4;
    case SgbmMode::kSgbm:
      break;
  }
  return cv::StereoSGBM::MODE_SGBM;
}

}  // namespace

std::optional<OptionProblem> FindMatcherOptionsProblem(const MatcherOptions& o) {
  const bool bm = o.algorithm == MatcherAlgorithm::kBlockMatching;
  if (o.min_disparity < 0) {
    return Problem("min_disparity",
                   Got(o.min_disparity) + "expected >= 0 (disparity 0 marks no match)");
  }
  if (o.num_disparities < 16 || o.num_disparities % 16 != 0) {
    return Problem("num_disparities",
                   Got(o.num_disparities) + "expected a positive multiple of 16");
  }
  const int min_block = bm ? 5 : 1;
  if (o.block_size < min_block || o.block_size > 255 || o.block_size % 2 == 0) {
    return Problem("block_size", Got(o.block_size) + "expected an odd number in [" +
                                     std::to_string(min_block) + ", 255]" +
                                     (bm ? " for StereoBM" : " for StereoSGBM"));
  }
  if (o.uniqueness_ratio < 0 || o.uniqueness_ratio > 100) {
    return Problem("uniqueness_ratio",
                   Got(o.uniqueness_ratio) + "expected a percentage in [0, 100]");
  }
  if (o.speckle_window_size < 0) {
    return Problem("speckle_window_size",
                   Got(o.speckle_window_size) + "expected >= 0 (0 disables speckle removal)");
  }
  if (o.speckle_range_px < 0) {
    return Problem("speckle_range_px", Got(o.speckle_range_px) + "expected >= 0");
  }
  if (o.disp12_max_diff_px < -1) {
    return Problem("disp12_max_diff_px",
                   Got(o.disp12_max_diff_px) + "expected >= 0, or -1 to disable the check");
  }
  if (bm) {
    if (o.pre_filter_cap < 1 || o.pre_filter_cap > 63) {
      return Problem("pre_filter_cap", Got(o.pre_filter_cap) + "expected [1, 63] for StereoBM");
    }
    if (o.pre_filter_size < 5 || o.pre_filter_size > 255 || o.pre_filter_size % 2 == 0) {
      return Problem("pre_filter_size",
                     Got(o.pre_filter_size) + "expected an odd number in [5, 255]");
    }
    if (o.texture_threshold < 0) {
      return Problem("texture_threshold", Got(o.texture_threshold) + "expected >= 0");
    }
  } else {
    if (o.pre_filter_cap < 1) {
      return Problem("pre_filter_cap", Got(o.pre_filter_cap) + "expected >= 1 for StereoSGBM");
    }
    if (o.p1 < 0) return Problem("p1", Got(o.p1) + "expected >= 0 (0 = 8 * block_size^2)");
    if (o.p2 < 0) return Problem("p2", Got(o.p2) + "expected >= 0 (0 = 32 * block_size^2)");
    if (EffectiveP2(o) <= EffectiveP1(o)) {
      return Problem("p2", "got " + std::to_string(EffectiveP2(o)) + ", expected more than p1 (" +
                               std::to_string(EffectiveP1(o)) + ")");
    }
  }
  return std::nullopt;
}

int EffectiveP1(const MatcherOptions& o) {
  return o.p1 > 0 ? o.p1 : 8 * o.block_size * o.block_size;
}

int EffectiveP2(const MatcherOptions& o) {
  return o.p2 > 0 ? o.p2 : 32 * o.block_size * o.block_size;
}

namespace {

// Smallest fixed-point value that is a match: at least min_disparity, and a
// zero disparity (a point at infinity) is no use either.
int LowestMatch(int min_disparity) { return std::max(1, min_disparity * kFixedPointScale); }

}  // namespace

DisparityRange MatcherDisparityRange(const MatcherOptions& o) {
  DisparityRange r;
  r.min_px = static_cast<double>(LowestMatch(o.min_disparity)) / kFixedPointScale;
  r.max_px = o.min_disparity + o.num_disparities - 1;
  r.step_px = 1.0 / kFixedPointScale;
  return r;
}

cv::Rect ValidWindow(cv::Size image_size, const MatcherOptions& o) {
  const int half_block = o.block_size / 2;
  const int max_d = o.min_disparity + o.num_disparities - 1;
  const int x0 = max_d + half_block;
  const int x1 = image_size.width - half_block;
  const int y0 = half_block;
  const int y1 = image_size.height - half_block;
  if (x1 <= x0 || y1 <= y0) return cv::Rect();
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

void FixedPointToDisparity(const cv::Mat& fixed_point, int min_disparity, cv::Rect window,
                           cv::Mat* disparity) {
  CV_Assert(fixed_point.type() == CV_16SC1);
  disparity->create(fixed_point.size(), CV_32FC1);
  const int lowest = LowestMatch(min_disparity);
  const cv::Rect all(0, 0, fixed_point.cols, fixed_point.rows);
  const cv::Rect keep = window.empty() ? all : (window & all);
  constexpr float kScale = 1.0f / kFixedPointScale;
  for (int v = 0; v < fixed_point.rows; ++v) {
    float* out = disparity->ptr<float>(v);
    if (v < keep.y || v >= keep.y + keep.height) {
      std::fill(out, out + fixed_point.cols, 0.0f);
      continue;
    }
    const std::int16_t* in = fixed_point.ptr<std::int16_t>(v);
    std::fill(out, out + keep.x, 0.0f);
    for (int u = keep.x; u < keep.x + keep.width; ++u) {
      const int raw = in[u];
      out[u] = raw >= lowest ? static_cast<float>(raw) * kScale : 0.0f;
    }
    std::fill(out + keep.x + keep.width, out + fixed_point.cols, 0.0f);
  }
}

StereoMatcher::StereoMatcher(const MatcherOptions& options) : options_(options) {
  if (const auto problem = FindMatcherOptionsProblem(options_)) {
    throw std::invalid_argument("stereo matcher option " + problem->ToString());
  }
  const MatcherOptions& o = options_;
  if (o.algorithm == MatcherAlgorithm::kBlockMatching) {
    cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(o.num_disparities, o.block_size);
    bm->setMinDisparity(o.min_disparity);
    bm->setUniquenessRatio(o.uniqueness_ratio);
    bm->setSpeckleWindowSize(o.speckle_window_size);
    // StereoBM compares speckles on its fixed-point output; StereoSGBM scales
    // the range itself.
    bm->setSpeckleRange(o.speckle_range_px * kFixedPointScale);
    bm->setDisp12MaxDiff(o.disp12_max_diff_px);
    bm->setPreFilterCap(o.pre_filter_cap);
    bm->setPreFilterType(ToOpenCv(o.pre_filter_type));
    bm->setPreFilterSize(o.pre_filter_size);
    bm->setTextureThreshold(o.texture_threshold);
    matcher_ = bm;
  } else {
    matcher_ = cv::StereoSGBM::create(o.min_disparity, o.num_disparities, o.block_size,
                                      EffectiveP1(o), EffectiveP2(o), o.disp12_max_diff_px,
                                      o.pre_filter_cap, o.uniqueness_ratio, o.speckle_window_size,
                                      o.speckle_range_px, ToOpenCv(o.sgbm_mode));
  }
}

void StereoMatcher::Compute(const cv::Mat& left, const cv::Mat& right, cv::Mat* disparity) {
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1) {
    throw std::invalid_argument("stereo matcher: left and right must be CV_8UC1 grey images");
  }
  if (left.size() != right.size()) {
    throw std::invalid_argument("stereo matcher: left is " + std::to_string(left.cols) + "x" +
                                std::to_string(left.rows) + " but right is " +
                                std::to_string(right.cols) + "x" + std::to_string(right.rows));
  }
  const cv::Rect window = ValidWindow(left.size(), options_);
  if (window.empty()) {
    throw std::invalid_argument(
        "stereo matcher: a " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
        " image leaves no valid window for min_disparity + num_disparities = " +
        std::to_string(options_.min_disparity + options_.num_disparities) +
        " and block_size = " + std::to_string(options_.block_size));
  }
  matcher_->compute(left, right, fixed_point_);
  FixedPointToDisparity(fixed_point_, options_.min_disparity,
                        options_.crop_to_valid_window ? window : cv::Rect(), disparity);
}

}  // namespace xhmap::stereo
