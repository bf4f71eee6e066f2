// A disparity file in PNG or PGM (8-bit plain, 16-bit plain with a scale,
// KITTI's 16-bit value / 256): ReadDisparity as xhmap-calibrate and the
// camera's disparity replay call it. The first input byte picks the format
// asked for, the rest is the file. The documented failure is
// DisparityIoError; anything else escaping, or a map that is not CV_32FC1
// with finite non-negative values, is a finding.
#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

#include "services/common/disparity_io/disparity_io.h"
#include "tests/fuzz/disparity_map_check.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  using xhmap::io::DisparityFormat;
  constexpr DisparityFormat kFormats[] = {DisparityFormat::kAuto, DisparityFormat::kPlain8,
                                          DisparityFormat::kPlain16, DisparityFormat::kKitti16};
  const DisparityFormat format = kFormats[data[0] % 4];
  const double scale16 = 1.0 / (1 + data[0] / 4);
  static xhmap::fuzz::ScratchFile file(".png");
  const std::string& path = file.Write(data + 1, size - 1);
  cv::Mat map;
  try {
    map = xhmap::io::ReadDisparity(path, format, scale16);
  } catch (const xhmap::io::DisparityIoError&) {
    return 0;
  }
  xhmap::fuzz::CheckDisparityMap(map);
  return 0;
}
