#include "services/camera/scene/random.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"

namespace xhmap::scene {
namespace {

using testing::DispAt;
using testing::MakeBox;

// --- Noise and determinism ----------------------------------------------------------

TEST(SceneNoiseTest, SameSeedSameFramesAnyOrder) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.boxes.push_back(MakeBox(2.5, 0.4, 0.4, 0.4, 0.8));
  o.noise = NoiseOptions{0.3, 0.05, 3.0, 42};
  const Frame a1 = Scene(o).Render(0.5, true);
  const Scene other(o);
  other.Render(0.0, true);
  const Frame a2 = other.Render(0.5, true);
  EXPECT_EQ(cv::norm(a1.disparity, a2.disparity, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a1.left, a2.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a1.right, a2.right, cv::NORM_INF), 0.0);
  o.noise.seed = 43;
  const Frame b = Scene(o).Render(0.5, true);
  EXPECT_GT(cv::norm(a1.disparity, b.disparity, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a1.left, b.left, cv::NORM_INF), 0.0);
  // Another time gives other noise.
  const Frame c = other.Render(0.6, false);
  EXPECT_GT(cv::norm(a1.disparity, c.disparity, cv::NORM_INF), 0.0);
}

TEST(SceneNoiseTest, DisparityNoiseHasTheConfiguredSigmaAndDropouts) {
  SceneOptions exact = testing::DemoCameraScene(0.1);
  SceneOptions noisy = exact;
  constexpr double kSigma = 0.5;
  constexpr double kDropout = 0.1;
  noisy.noise = NoiseOptions{kSigma, kDropout, 0.0, 7};
  const Frame fe = Scene(exact).Render(1.0);
  const Frame fn = Scene(noisy).Render(1.0);
  EXPECT_EQ(cv::countNonZero(fe.label != fn.label), 0);  // labels before noise
  int valid = 0, dropped = 0, within_sigma = 0;
  double sum = 0.0, sum2 = 0.0;
  for (int v = 0; v < fe.disparity.rows; ++v) {
    for (int u = 0; u < fe.disparity.cols; ++u) {
      const float d = DispAt(fe, u, v);
      if (d <= 0.0f) {
        ASSERT_EQ(DispAt(fn, u, v), 0.0f);  // no match stays no match
        continue;
      }
      ++valid;
      const float dn = DispAt(fn, u, v);
      if (dn == 0.0f) {
        ++dropped;
        continue;
      }
      sum += dn - d;
      sum2 += (dn - d) * (dn - d);
      within_sigma += std::abs(dn - d) < kSigma;
    }
  }
  ASSERT_GT(valid, 100000);
  const int kept = valid - dropped;
  const double mean = sum / kept;
  const double sigma = std::sqrt(sum2 / kept - mean * mean);
  EXPECT_NEAR(double(dropped) / valid, kDropout, 0.005);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sigma, kSigma, 0.01);
  // Gaussian shape: 68.27 % within one sigma.
  EXPECT_NEAR(double(within_sigma) / kept, 0.6827, 0.005);
}

TEST(SceneNoiseTest, ImageNoiseHasTheConfiguredSigma) {
  SceneOptions exact = testing::DemoCameraScene(0.1);
  SceneOptions noisy = exact;
  constexpr double kSigma = 3.0;
  noisy.noise.image_sigma = kSigma;
  const Frame fe = Scene(exact).Render(0.0, true);
  const Frame fn = Scene(noisy).Render(0.0, true);
  for (const bool left : {true, false}) {
    const cv::Mat& e = left ? fe.left : fe.right;
    const cv::Mat& n = left ? fn.left : fn.right;
    double sum = 0.0, sum2 = 0.0;
    int count = 0;
    for (int v = 0; v < e.rows; ++v) {
      for (int u = 0; u < e.cols; ++u) {
        const int g = e.at<std::uint8_t>(v, u);
        if (g < 20 || g > 235) continue;  // away from clamping
        const double diff = n.at<std::uint8_t>(v, u) - g;
        sum += diff;
        sum2 += diff * diff;
        ++count;
      }
    }
    ASSERT_GT(count, 100000);
    const double mean = sum / count;
    // Rounding to grey levels adds 1/12 to the variance.
    EXPECT_NEAR(std::sqrt(sum2 / count - mean * mean), std::sqrt(kSigma * kSigma + 1.0 / 12.0),
                0.05)
        << (left ? "left" : "right");
    EXPECT_NEAR(mean, 0.0, 0.05);
  }
  // The two views get independent noise.
  cv::Mat dl, dr;
  cv::subtract(fn.left, fe.left, dl, cv::noArray(), CV_16S);
  cv::subtract(fn.right, fe.right, dr, cv::noArray(), CV_16S);
  EXPECT_GT(cv::norm(dl, dr, cv::NORM_L1), 0.0);
}

TEST(SceneRandomTest, NormalTableHoldsSymmetricQuantiles) {
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.841344746068543), 1.0, 1e-9);
  EXPECT_NEAR(NormalQuantile(0.001), -3.090232306167814, 1e-9);  // the tail branch
  const std::vector<float>& table = NormalTable();
  ASSERT_EQ(table.size(), static_cast<std::size_t>(kNormalTableSize));
  for (int i = 0; i < kNormalTableSize; i += 997) {
    EXPECT_EQ(table[i], -table[kNormalTableSize - 1 - i]) << i;
  }
  EXPECT_LT(table.front(), -4.0);
  EXPECT_TRUE(std::is_sorted(table.begin(), table.end()));
}

TEST(SceneRandomTest, FrameSeedsDifferByTimeAndStream) {
  EXPECT_EQ(FrameSeed(1, 0.5, 7), FrameSeed(1, 0.5, 7));
  EXPECT_NE(FrameSeed(1, 0.5, 7), FrameSeed(1, 0.5, 8));
  EXPECT_NE(FrameSeed(1, 0.5, 7), FrameSeed(1, 0.6, 7));
  EXPECT_NE(FrameSeed(1, 0.5, 7), FrameSeed(2, 0.5, 7));
}

TEST(SceneRandomTest, NoNoiseLeavesTheDisparityAlone) {
  cv::Mat d(4, 5, CV_32FC1, cv::Scalar(3.5f));
  const cv::Mat before = d.clone();
  AddDisparityNoise(NoiseOptions{}, 42, d);
  EXPECT_EQ(cv::norm(d, before, cv::NORM_INF), 0.0);
  cv::Mat image(4, 5, CV_8UC1, cv::Scalar(100));
  AddImageNoise(0.0, 42, image);
  EXPECT_EQ(cv::countNonZero(image != 100), 0);
}

}  // namespace
}  // namespace xhmap::scene
