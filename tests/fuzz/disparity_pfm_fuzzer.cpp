// A disparity file in PFM: ReadDisparity as xhmap-calibrate and the
// camera's disparity replay call it. The documented failure is
// DisparityIoError; anything else escaping, or a map that is not CV_32FC1
// with finite non-negative values, is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

#include "services/common/disparity_io/disparity_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static xhmap::fuzz::ScratchFile file(".pfm");
  const std::string& path = file.Write(data, size);
  cv::Mat map;
  try {
    map = xhmap::io::ReadDisparity(path, xhmap::io::DisparityFormat::kPfm);
  } catch (const xhmap::io::DisparityIoError&) {
    return 0;
  }
  XHMAP_FUZZ_CHECK(!map.empty() && map.type() == CV_32FC1);
  for (int r = 0; r < map.rows; ++r) {
    const float* row = map.ptr<float>(r);
    for (int c = 0; c < map.cols; ++c) XHMAP_FUZZ_CHECK(std::isfinite(row[c]) && row[c] >= 0.0f);
  }
  return 0;
}
