#ifndef XHMAP_XH_DEPTH_FOLD_H_
#define XHMAP_XH_DEPTH_FOLD_H_

#include <cstdint>
#include <vector>

#include "services/obstacle/xh/xh_map.h"

namespace xhmap::xh {

// Disparity noise spreads the pixels of one surface over the neighbouring
// disparity bins of its band: with 0.5 px of noise and 1 px bins a box at
// 5 m leaves cells 0.4 m in front of it and behind it with an eighth of its
// count, enough to be obstacles of their own. Folding gives those pixels
// back: within 'window_sigmas' noise stds of a cell (rounded up to whole
// bins), in the same band, the
// cell with the largest count takes the pixels (count and sums) of every
// cell that has less than 'ratio' of its count. A surface that really
// spans several bins (a side face seen at an angle) has cells of similar
// counts and keeps them.
struct DepthFoldOptions {
  double window_sigmas = 2.0;  // 0: no folding
  double ratio = 0.65;         // (0, 1]
};

// Throws std::invalid_argument naming the first unusable value.
void ValidateDepthFoldOptions(const DepthFoldOptions& options);

class DepthFolder {
 public:
  explicit DepthFolder(const DepthFoldOptions& options);

  // Folds 'map' for a disparity noise std of noise_px [px]; returns the
  // pixels moved. No allocation after the first map of a size.
  std::uint64_t Fold(double noise_px, XhMap& map);

 private:
  DepthFoldOptions options_;
  std::vector<std::uint32_t> band_counts_;  // one band's counts before folding
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_DEPTH_FOLD_H_
