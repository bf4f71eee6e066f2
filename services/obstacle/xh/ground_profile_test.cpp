#include "services/obstacle/xh/ground_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"

namespace xhmap::xh {
namespace {

constexpr double kDeg = geometry::kRadPerDeg;
constexpr double kHeightM = 0.6;
constexpr double kPitch = 0.1;
constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kNoFloor = std::numeric_limits<double>::infinity();

geometry::StereoIntrinsics Geometry() { return {486.0, 0.12, 319.5, 239.5}; }

// The exact band of a flat floor for this camera.
FloorBand Band() {
  const geometry::StereoIntrinsics g = Geometry();
  const double increment = kHeightM / (g.baseline_m * std::cos(kPitch));
  FloorBand b;
  b.reference_disparity_px = 10.0;
  b.base_row_px = g.cy_px - g.focal_px * std::tan(kPitch) + 10.0 * increment;
  b.increment_rows_per_px = increment;
  b.spread_rows = 2.0;
  return b;
}

// A ground that is flat up to ramp_x_m, then rises with 'slope' (falls
// when negative), and ends at end_x_m; x is forward in the robot's frame.
struct Ground {
  double ramp_x_m = 1e9;
  double slope_rad = 0.0;
  double end_x_m = kNoFloor;
  double Height(double x) const {
    return x > ramp_x_m ? (x - ramp_x_m) * std::tan(slope_rad) : 0.0;
  }
};

// Exact disparity of the ground, every column alike (the ground depends on
// x only); 0 where the ray meets no ground. 'visible_columns' of the width
// (from the left) see the ground, the rest nothing.
cv::Mat Render(const Ground& ground, double visible_columns = 1.0) {
  const geometry::StereoIntrinsics g = Geometry();
  cv::Mat d(kHeight, kWidth, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < kHeight; ++v) {
    const double slope_y = (v - g.cy_px) / g.focal_px;
    auto above = [&](double z) {  // the ray's height over the ground at depth z
      const double y = slope_y * z;
      const double x = z * std::cos(kPitch) - y * std::sin(kPitch);
      return kHeightM - z * std::sin(kPitch) - y * std::cos(kPitch) - ground.Height(x);
    };
    double z_hit = -1.0;
    for (double z = 0.05; z < 40.0; z += 0.01) {
      if (above(z) <= 0.0) {
        double lo = z - 0.01, hi = z;
        for (int i = 0; i < 40; ++i) {
          const double mid = 0.5 * (lo + hi);
          (above(mid) > 0.0 ? lo : hi) = mid;
        }
        z_hit = hi;
        break;
      }
    }
    if (z_hit <= 0.0) continue;
    const double x = z_hit * std::cos(kPitch) - slope_y * z_hit * std::sin(kPitch);
    if (x > ground.end_x_m) continue;
    const float disparity = static_cast<float>(g.focal_px * g.baseline_m / z_hit);
    float* row = d.ptr<float>(v);
    for (int u = 0; u < static_cast<int>(visible_columns * kWidth); ++u) row[u] = disparity;
  }
  return d;
}

cv::Mat AddNoise(const cv::Mat& exact, double sigma, double dropout, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  cv::Mat d = exact.clone();
  for (int v = 0; v < d.rows; ++v) {
    float* row = d.ptr<float>(v);
    for (int u = 0; u < d.cols; ++u) {
      if (row[u] <= 0.0f) continue;
      row[u] = uniform(rng) < dropout ? 0.0f : std::max(0.1f, row[u] + noise(rng));
    }
  }
  return d;
}

GroundFrame Frame() {
  GroundFrame f;
  f.geometry = Geometry();
  f.pitch_rad = kPitch;
  f.band = Band();
  f.first_row = 160;
  f.min_disparity_px = 9.0;  // 6.5 m
  return f;
}

// H of the profile at depth z [m], by its knots.
double ProfileHeight(const GroundProfileStats& s, double z) {
  for (std::size_t k = 0; k + 1 < s.knot_depth_m.size(); ++k) {
    const double za = s.knot_depth_m[k], zb = s.knot_depth_m[k + 1];
    if (z >= za && z <= zb) {
      return s.knot_height_m[k] +
             (s.knot_height_m[k + 1] - s.knot_height_m[k]) * (z - za) / (zb - za);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// True height of 'ground' at the depth z of a point on it (z along the
// pitched axis; for the flat-then-ramp ground x = z / cos(pitch) - (h - H)
// tan(pitch), solved by iteration).
double GroundHeightAtDepth(const Ground& ground, double z) {
  double h = 0.0;
  for (int i = 0; i < 20; ++i) {
    const double x = z / std::cos(kPitch) - (kHeightM - h) * std::tan(kPitch);
    h = ground.Height(x);
  }
  return h;
}

TEST(GroundProfileTest, FlatFloorIsTheCalibratedBand) {
  GroundProfileEstimator e({});
  FloorRows rows;
  const GroundProfileStats& s = e.Estimate(Render({}), Frame(), rows);
  ASSERT_TRUE(s.ok);
  EXPECT_GE(s.seen_to_m, 6.5);
  for (double h : s.knot_height_m) EXPECT_NEAR(h, 0.0, 0.005);
  ASSERT_EQ(rows.rows(), kHeight);
  for (int v = 200; v < kHeight; ++v) {
    const double line = FloorDisparityAtRow(Band(), v);
    if (line < 9.5) continue;
    EXPECT_NEAR(rows.line_disparity_px[v], line, 0.02) << "row " << v;
  }
}

TEST(GroundProfileTest, FollowsRampsUpAndDown) {
  // Down slopes are seen at a grazing angle, so they are checked to 5 m;
  // a 10 degree one from 3 m fills 3 sampled rows out to 15 m, too few to
  // follow (FollowsTheGroundUpToADownSlopeSeenEdgeOn).
  for (double degrees : {3.0, 5.0, 10.0, -3.0, -5.0}) {
    const Ground ground{3.0, degrees * kDeg};
    GroundProfileEstimator e({});
    FloorRows rows;
    const GroundProfileStats& s = e.Estimate(Render(ground), Frame(), rows);
    SCOPED_TRACE(degrees);
    ASSERT_TRUE(s.ok);
    const double checked_to = degrees > 0.0 ? 6.0 : 5.0;
    EXPECT_GE(s.seen_to_m, checked_to);
    for (double z = 1.5; z < checked_to; z += 0.25) {
      EXPECT_NEAR(ProfileHeight(s, z), GroundHeightAtDepth(ground, z), 0.03) << "at " << z << " m";
    }
    if (degrees > 0.0) {
      EXPECT_NEAR(s.max_slope_rad, degrees * kDeg, 1.0 * kDeg);
    }
  }
}

TEST(GroundProfileTest, FollowsTheGroundUpToADownSlopeSeenEdgeOn) {
  const Ground ground{3.0, -10.0 * kDeg};
  GroundProfileEstimator e({});
  FloorRows rows;
  const GroundProfileStats& s = e.Estimate(Render(ground), Frame(), rows);
  ASSERT_TRUE(s.ok);
  EXPECT_GE(s.seen_to_m, 3.0);
  // Never above the ground: the ground there is not removed, and it lies
  // below every obstacle height.
  for (double z = 1.5; z < s.seen_to_m; z += 0.25) {
    EXPECT_GE(ProfileHeight(s, z), GroundHeightAtDepth(ground, z) - 0.01) << "at " << z << " m";
  }
}

TEST(GroundProfileTest, SlopesSteeperThanTheLimitAreNotGround) {
  const Ground steep{3.0, 15.0 * kDeg};
  GroundProfileEstimator e({});
  FloorRows rows;
  e.Estimate(Render(steep), Frame(), rows);  // measures the (lack of) noise
  const GroundProfileStats& s = e.Estimate(Render(steep), Frame(), rows);
  ASSERT_TRUE(s.ok);
  EXPECT_LT(s.seen_to_m, 4.5);
  EXPECT_GE(s.seen_to_m, 2.5);
  // The same slope with the limit raised to 16 degrees is followed.
  GroundProfileOptions o;
  o.slope_limit_rad = 16.0 * kDeg;
  GroundProfileEstimator wide(o);
  EXPECT_GE(wide.Estimate(Render(steep), Frame(), rows).seen_to_m, 6.0);
}

TEST(GroundProfileTest, FittedSlopeStaysWithinTheLimit) {
  GroundProfileOptions o;
  o.slope_limit_rad = 10.0 * kDeg;
  for (double degrees : {9.0, 11.0}) {
    GroundProfileEstimator e(o);
    FloorRows rows;
    const GroundProfileStats& s = e.Estimate(Render({3.0, degrees * kDeg}), Frame(), rows);
    SCOPED_TRACE(degrees);
    ASSERT_TRUE(s.ok);
    EXPECT_LE(s.max_slope_rad, 10.0 * kDeg + 1e-9);
    if (degrees < 10.0) {
      EXPECT_NEAR(s.max_slope_rad, degrees * kDeg, 0.5 * kDeg);
    }
  }
}

TEST(GroundProfileTest, EndsWhereTheFloorEnds) {
  const Ground ground{1e9, 0.0, 4.5};
  GroundProfileEstimator e({});
  FloorRows rows;
  const GroundProfileStats& s = e.Estimate(Render(ground), Frame(), rows);
  ASSERT_TRUE(s.ok);
  EXPECT_LE(s.seen_to_m, 5.0);
  EXPECT_GE(s.seen_to_m, 3.5);
  // Rows that look past the end have no floor.
  const int beyond = static_cast<int>(FloorRow(Band(), 486.0 * 0.12 / 5.5));
  EXPECT_TRUE(rows.interval[beyond].empty());
  EXPECT_FALSE(std::isfinite(rows.line_disparity_px[beyond]));
}

TEST(GroundProfileTest, MeasuresTheDisparityNoise) {
  // Every second column too: the near segments' pixels are then more than
  // the 2048 the noise is measured on, and one in every few is taken.
  for (const int column_step : {24, 2}) {
    GroundProfileOptions o;
    o.column_step = column_step;
    for (double sigma : {0.15, 0.5, 1.0}) {
      GroundProfileEstimator e(o);
      FloorRows rows;
      const cv::Mat exact = Render({});
      for (unsigned frame = 0; frame < 4; ++frame) {
        e.Estimate(AddNoise(exact, sigma, 0.1, 11 + frame), Frame(), rows);
      }
      SCOPED_TRACE(sigma);
      SCOPED_TRACE(column_step);
      EXPECT_NEAR(e.noise_px(), sigma, 0.2 * sigma + 0.03);
      EXPECT_TRUE(e.stats().ok);
      EXPECT_GE(e.stats().seen_to_m, 6.0);
      // The band covers the noise: nearly every floor pixel of a row is in it.
      const int v = 400;
      const DisparityInterval band = rows.interval[v];
      EXPECT_NEAR(band.hi - band.lo, 2.0 * std::clamp(3.0 * e.stats().noise_px, 0.5, 4.0), 1e-9);
    }
  }
}

TEST(GroundProfileTest, TheBandReachesPastTheRangeByItsSpread) {
  // Seen to the range's end (9 px), the floor goes on, rows only, to where
  // the band no longer reaches into the range: 9 - 3 noise stds. Noise
  // throws the pixels of rows beyond the last knot into the farthest bins,
  // and a row without a floor keeps them all.
  const double fb = 486.0 * 0.12;
  auto row_at = [&](double d) { return static_cast<int>(std::lround(FloorRow(Band(), d))); };
  {
    GroundProfileEstimator e({});
    FloorRows rows;
    const cv::Mat exact = Render({});
    for (unsigned frame = 0; frame < 4; ++frame) {
      e.Estimate(AddNoise(exact, 1.0, 0.1, 31 + frame), Frame(), rows);
    }
    const double spread = std::clamp(3.0 * e.stats().noise_px, 0.5, 4.0);
    ASSERT_GT(spread, 2.5);
    ASSERT_GE(e.stats().seen_to_m, fb / 9.0 - 0.5) << "seen to the range's last segment";
    EXPECT_LT(e.stats().seen_to_m, fb / 8.0);  // the knots stop at the range
    // The line goes on with the last segment's slope, a little off the
    // flat floor this test's rows are taken on: a margin of 1 px.
    EXPECT_TRUE(std::isfinite(rows.line_disparity_px[row_at(9.0 - spread + 1.0)]));
    EXPECT_FALSE(std::isfinite(rows.line_disparity_px[row_at(9.0 - spread - 1.0)]));
  }
  // Without noise the band is 0.5 px wide: one more knot, then no floor.
  GroundProfileEstimator e({});
  FloorRows rows;
  e.Estimate(Render({}), Frame(), rows);
  const GroundProfileStats& s = e.Estimate(Render({}), Frame(), rows);
  const double last_knot_d = fb / s.knot_depth_m.back();
  EXPECT_NEAR(s.knot_depth_m.back(), s.seen_to_m + 0.5, 1e-9);
  EXPECT_TRUE(std::isfinite(rows.line_disparity_px[row_at(last_knot_d + 0.1)]));
  EXPECT_FALSE(std::isfinite(rows.line_disparity_px[row_at(last_knot_d - 0.3)]));
}

TEST(GroundProfileTest, SupportFractionEndsAHalfSeenFloor) {
  // A floor seen in 30 % of the columns: enough for a fraction of 0.25,
  // not for 0.35.
  GroundProfileOptions o;
  o.min_support_fraction = 0.25;
  FloorRows rows;
  EXPECT_GE(GroundProfileEstimator(o).Estimate(Render({}, 0.3), Frame(), rows).seen_to_m, 6.0);
  o.min_support_fraction = 0.35;
  EXPECT_FALSE(GroundProfileEstimator(o).Estimate(Render({}, 0.3), Frame(), rows).ok);
}

TEST(GroundProfileTest, EightBitDisparity) {
  cv::Mat bytes;
  Render({3.0, 5.0 * kDeg}).convertTo(bytes, CV_8UC1);
  GroundProfileEstimator e({});
  FloorRows rows;
  const GroundProfileStats& s = e.Estimate(bytes, Frame(), rows);
  ASSERT_TRUE(s.ok);
  EXPECT_GE(s.seen_to_m, 5.0);
}

TEST(GroundProfileTest, RefusesUnusableOptions) {
  auto refused = [](auto change) {
    GroundProfileOptions o;
    change(o);
    EXPECT_THROW(ValidateGroundProfileOptions(o), std::invalid_argument);
  };
  auto taken = [](auto change) {
    GroundProfileOptions o;
    change(o);
    EXPECT_NO_THROW(ValidateGroundProfileOptions(o));
  };
  taken([](GroundProfileOptions& o) { o.slope_limit_rad = 0.7; });
  refused([](GroundProfileOptions& o) { o.slope_limit_rad = 0.7001; });
  refused([](GroundProfileOptions& o) { o.slope_limit_rad = -0.01; });
  taken([](GroundProfileOptions& o) { o.knot_spacing_m = 0.05; });
  refused([](GroundProfileOptions& o) { o.knot_spacing_m = 0.049; });
  refused([](GroundProfileOptions& o) { o.column_step = 0; });
  refused([](GroundProfileOptions& o) { o.row_step = 17; });
  refused([](GroundProfileOptions& o) { o.max_spread_px = 0.4; });
  refused([](GroundProfileOptions& o) { o.min_support_fraction = 1.01; });
  refused([](GroundProfileOptions& o) { o.noise_sigmas = std::nan(""); });
  GroundProfileEstimator e({});
  FloorRows rows;
  GroundFrame frame = Frame();
  frame.min_disparity_px = 0.0;
  EXPECT_THROW(e.Estimate(Render({}), frame, rows), std::invalid_argument);
  cv::Mat wrong(4, 4, CV_16UC1);
  EXPECT_THROW(e.Estimate(wrong, Frame(), rows), std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::xh
