// A disparity file in PFM: ReadDisparity as xhmap-calibrate and the
// camera's disparity replay call it. The documented failure is
// DisparityIoError; anything else escaping, or a map that is not CV_32FC1
// with finite non-negative values, is a finding.
#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

#include "services/common/disparity_io/disparity_io.h"
#include "tests/fuzz/disparity_map_check.h"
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
  xhmap::fuzz::CheckDisparityMap(map);
  return 0;
}
