#ifndef XHMAP_TESTS_FUZZ_DISPARITY_MAP_CHECK_H_
#define XHMAP_TESTS_FUZZ_DISPARITY_MAP_CHECK_H_

#include <cmath>

#include <opencv2/core.hpp>

#include "tests/fuzz/fuzz_support.h"

namespace xhmap::fuzz {

// What ReadDisparity promises for a map it returns, whatever the file: a
// non-empty CV_32FC1 map of finite, non-negative disparities.
inline void CheckDisparityMap(const cv::Mat& map) {
  XHMAP_FUZZ_CHECK(!map.empty() && map.type() == CV_32FC1);
  for (int r = 0; r < map.rows; ++r) {
    const float* row = map.ptr<float>(r);
    for (int c = 0; c < map.cols; ++c) XHMAP_FUZZ_CHECK(std::isfinite(row[c]) && row[c] >= 0.0f);
  }
}

}  // namespace xhmap::fuzz

#endif  // XHMAP_TESTS_FUZZ_DISPARITY_MAP_CHECK_H_
