#include "services/obstacle/xh/xh_map.h"

#include <stdexcept>

namespace xhmap::xh {
namespace {

template <typename T>
void AccumulateRows(const cv::Mat& disparity, int first_row, XhMap& map) {
  const XhMapLayout& l = map.layout;
  for (int v = first_row; v < disparity.rows; ++v) {
    const T* row = disparity.ptr<T>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      const float d = static_cast<float>(row[u]);
      const int bin = l.BinOf(d);
      if (bin < 0) continue;
      const int i = l.Index(l.BandOf(u), bin);
      ++map.counts[i];
      map.column_sum[i] += u;
      map.disparity_sum[i] += d;
    }
  }
}

}  // namespace

void AccumulateXhMap(const cv::Mat& disparity, int first_row, XhMap& map) {
  if (disparity.type() == CV_32FC1) {
    AccumulateRows<float>(disparity, first_row, map);
  } else if (disparity.type() == CV_8UC1) {
    AccumulateRows<std::uint8_t>(disparity, first_row, map);
  } else {
    throw std::invalid_argument("AccumulateXhMap: disparity must be CV_32FC1 or CV_8UC1");
  }
}

}  // namespace xhmap::xh
