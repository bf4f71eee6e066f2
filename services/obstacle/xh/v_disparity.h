#ifndef XHMAP_XH_V_DISPARITY_H_
#define XHMAP_XH_V_DISPARITY_H_

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace xhmap::xh {

// One disparity level's floor row candidate (the v-disparity peak).
struct LevelPoint {
  double disparity_px = 0.0;  // mean disparity of the peak's pixels
  double row_px = 0.0;        // centroid row of the peak
  double pixels = 0.0;        // pixels in the peak
  bool inlier = false;
};

// Row histograms per disparity level (the v-disparity image), with fine
// sub-levels for the residuals.
class VDisparity {
 public:
  VDisparity() = default;
  // 'sub_levels' fine bins per level (odd, so a level centre is a fine
  // centre). Allocates.
  VDisparity(double min_disparity_px, double max_disparity_px, double level_width_px,
             int sub_levels, int rows);

  // Levels of 'width' whose centres run from 'min' to 'max'.
  static int LevelCount(double min, double max, double width);

  // Adds the valid pixels of every 'column_step'-th column. CV_32FC1 or
  // CV_8UC1 with 'rows' rows.
  void Add(const cv::Mat& disparity, int column_step = 1);
  void Clear();

  int levels() const { return levels_; }
  int rows() const { return rows_; }
  double LevelCentre(int level) const { return min_ + level * width_; }
  double FineCentre(int fine) const { return lo_ + (fine + 0.5) * fine_width_; }
  int fine_bins() const { return levels_ * sub_; }
  int sub_levels() const { return sub_; }
  std::uint32_t Fine(int fine, int row) const {
    return fine_[static_cast<std::size_t>(fine) * rows_ + row];
  }
  // The peak of each level with at least 'min_pixels' pixels.
  void Peaks(double min_pixels, std::vector<LevelPoint>& out) const;

 private:
  double min_ = 0.0;
  double width_ = 1.0;
  double lo_ = 0.0;
  double fine_width_ = 1.0;
  float lo_f_ = 0.0f;
  float inv_fine_width_f_ = 1.0f;
  int levels_ = 0;
  int sub_ = 1;
  int rows_ = 0;
  template <typename T>
  void AddRows(const cv::Mat& disparity, int step);

  std::vector<std::uint32_t> fine_;           // [fine * rows + row], a spare fine bin last
  mutable std::vector<std::uint32_t> level_;  // one level's rows (workspace)
  mutable std::vector<double> smooth_;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_V_DISPARITY_H_
