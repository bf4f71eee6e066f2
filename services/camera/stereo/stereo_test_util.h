#ifndef XHMAP_STEREO_STEREO_TEST_UTIL_H_
#define XHMAP_STEREO_STEREO_TEST_UTIL_H_

// Helpers shared by the stereo tests.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"

namespace xhmap::stereo::testing {

// Uniform random grey image, deterministic for a seed.
inline cv::Mat RandomImage(cv::Size size, unsigned seed) {
  cv::Mat image(size, CV_8UC1);
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> grey(0, 255);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) image.at<std::uint8_t>(v, u) = std::uint8_t(grey(random));
  }
  return image;
}

// The demo's camera and mounting (640x480, f = 486 px, B = 0.12 m, camera
// 0.6 m high, pitched 0.1 rad down) with two boxes and a cylinder between
// 2 and 4 m, no noise.
inline scene::SceneOptions TestScene() {
  scene::SceneOptions o = scene::testing::DemoCameraScene(0.1);
  o.boxes = {scene::testing::MakeBox(2.2, 0.5, 0.4, 0.5, 0.8),         // near
             scene::testing::MakeBox(4.0, -0.6, 0.5, 0.6, 1.0, 0.3)};  // far, turned
  o.cylinders = {scene::testing::MakeCylinder(3.0, -0.1, 0.2, 0.9)};
  return o;
}

// Median of |disparity - truth| over pixels where both are > 0, inside
// 'window', with truth up to 'max_truth_px' and a label accepted by
// 'keep_label'; also the share of such truth pixels that got a disparity and
// the share of matches off by more than 3 px (KITTI's "bad" pixels).
struct MatchQuality {
  double median_error_px = 0.0;
  double matched_fraction = 0.0;
  double bad_fraction = 0.0;  // share of matched pixels off by more than 3 px
  int truth_pixels = 0;
};

template <typename KeepLabel>
MatchQuality CompareWithTruth(const cv::Mat& disparity, const cv::Mat& truth, const cv::Mat& label,
                              cv::Rect window, double max_truth_px, KeepLabel keep_label) {
  std::vector<double> errors;
  MatchQuality q;
  for (int v = window.y; v < window.y + window.height; ++v) {
    for (int u = window.x; u < window.x + window.width; ++u) {
      const float t = truth.at<float>(v, u);
      if (!(t > 0.0f) || t > max_truth_px || !keep_label(label.at<std::uint16_t>(v, u))) continue;
      ++q.truth_pixels;
      const float d = disparity.at<float>(v, u);
      if (d > 0.0f) errors.push_back(std::abs(double(d) - double(t)));
    }
  }
  if (errors.empty() || q.truth_pixels == 0) {
    q.median_error_px = 1e9;
    return q;
  }
  const auto bad = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 3.0; });
  q.bad_fraction = double(bad) / double(errors.size());
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  q.median_error_px = errors[errors.size() / 2];
  q.matched_fraction = double(errors.size()) / double(q.truth_pixels);
  return q;
}

inline bool IsFloor(std::uint16_t label) { return label == scene::kLabelFloor; }
inline bool IsObstacle(std::uint16_t label) { return label >= scene::kLabelObstacleBase; }

// Folder of the shared real data, or "" when it is not there.
inline std::string SharedDataDir() {
  const char* source = std::getenv("XHMAP_SOURCE_DIR");
  if (source == nullptr) return "";
  const std::filesystem::path dir = std::filesystem::path(source) / ".." / "shared" / "data";
  std::error_code error;
  return std::filesystem::is_directory(dir, error) ? dir.string() : "";
}

inline std::string SourceDir() {
  const char* source = std::getenv("XHMAP_SOURCE_DIR");
  return source == nullptr ? "" : source;
}

}  // namespace xhmap::stereo::testing

#endif  // XHMAP_STEREO_STEREO_TEST_UTIL_H_
