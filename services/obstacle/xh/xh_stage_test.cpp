#include "services/obstacle/xh/xh_stage.h"

#include "services/obstacle/xh/demo_camera_testing.h"
#include "services/obstacle/xh/reference_xh_stage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-6;

XhStageParams Params(int width, int rows, int bands) {
  XhMapOptions o;
  o.band_count = bands;
  o.min_disparity_px = 9.0;
  o.max_disparity_px = 40.0;
  o.bin_width_px = 1.0;
  XhStageParams p;
  p.layout = XhMapLayout(o, width);
  p.floor_enabled = true;
  p.floor = DemoFloorBand(6.0);
  HeightBandOptions h;
  h.min_height_m = 0.1;
  h.max_height_m = 1.5;
  p.metric = MakeMetricBand(h, DemoGeometry(), 0.6, 0.1);
  p.first_row = FirstUsedRow(1.0 / 3.0, rows);
  return p;
}

// Floor disparities along each row, some obstacles, noise, no-match values
// and (for float) NaN, Inf and negative values.
cv::Mat TestFrame(int width, int rows, int type, std::uint64_t seed) {
  cv::RNG rng(seed);
  const FloorBand floor = DemoFloorBand(0.0);
  cv::Mat f(rows, width, CV_32FC1);
  for (int v = 0; v < rows; ++v) {
    float* row = f.ptr<float>(v);
    const double floor_d = FloorDisparityAtRow(floor, v);
    for (int u = 0; u < width; ++u) {
      double d = floor_d > 0.0 ? floor_d + rng.gaussian(0.4) : 0.0;
      if (u > width / 5 && u < width / 3 && v > rows / 3) d = 21.3 + rng.gaussian(0.3);
      if (u > width / 2 && u < width / 2 + 40 && v > rows / 2) d = 12.0 + 0.01 * u;
      if (rng.uniform(0.0, 1.0) < 0.03) d = rng.uniform(0.0, 60.0);
      if (rng.uniform(0.0, 1.0) < 0.05) d = 0.0;
      row[u] = static_cast<float>(d);
    }
  }
  if (type == CV_8UC1) return AsDisparityType(f, type);
  f.at<float>(rows - 1, 0) = std::numeric_limits<float>::quiet_NaN();
  f.at<float>(rows - 1, 1) = std::numeric_limits<float>::infinity();
  f.at<float>(rows - 1, 2) = -std::numeric_limits<float>::infinity();
  f.at<float>(rows - 1, 3) = -3.0f;
  f.at<float>(rows - 2, 4) = std::numeric_limits<float>::quiet_NaN();
  return f;
}

void ExpectSameMaps(const XhMap& a, const XhMap& b) {
  ASSERT_EQ(a.counts.size(), b.counts.size());
  for (std::size_t i = 0; i < a.counts.size(); ++i) {
    EXPECT_EQ(a.counts[i], b.counts[i]) << "cell " << i;
    EXPECT_EQ(a.floor_counts[i], b.floor_counts[i]) << "cell " << i;
    EXPECT_NEAR(a.column_sum[i], b.column_sum[i], kPrecision) << "cell " << i;
    EXPECT_NEAR(a.disparity_sum[i], b.disparity_sum[i], 1e-6 * (1.0 + b.disparity_sum[i]))
        << "cell " << i;
  }
}

void ExpectSameStats(const XhStageStats& a, const XhStageStats& b) {
  EXPECT_EQ(a.first_row, b.first_row);
  EXPECT_EQ(a.valid_pixels, b.valid_pixels);
  EXPECT_EQ(a.floor_pixels, b.floor_pixels);
  EXPECT_EQ(a.band_pixels, b.band_pixels);
  EXPECT_EQ(a.out_of_range_pixels, b.out_of_range_pixels);
  EXPECT_EQ(a.accepted_pixels, b.accepted_pixels);
}

// Every kernel set this CPU runs.
const std::vector<Kernels> kAllKernels = SupportedKernels();

// A new stage asking for 'kernels' gives 'expected' on 'frame'.
void ExpectStageGives(Kernels kernels, const cv::Mat& frame, const XhStageParams& p,
                      const XhMap& expected, const XhStageStats& expected_stats) {
  SCOPED_TRACE(KernelsName(kernels));
  XhStage stage(kernels);
  XhMap map;
  XhStageStats stats;
  stage.Run(frame, p, map, stats);
  ExpectSameMaps(map, expected);
  ExpectSameStats(stats, expected_stats);
}

struct Case {
  int width;
  int rows;
  int bands;
  int type;
  bool floor;
  bool metric;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.width << "x" << c.rows << " " << c.bands << " bands "
      << (c.type == CV_8UC1 ? "8-bit" : "float") << (c.floor ? " floor" : "")
      << (c.metric ? " metric" : "");
}

class UprightStageTest : public ::testing::TestWithParam<Case> {};

TEST_P(UprightStageTest, FusedPassEqualsReferenceStages) {
  const Case c = GetParam();
  XhStageParams p = Params(c.width, c.rows, c.bands);
  p.floor_enabled = c.floor;
  p.metric.enabled = c.metric;
  ReferenceXhStage reference;
  // One stage per kernel set, kept across the frames.
  std::vector<XhStage> fused(kAllKernels.begin(), kAllKernels.end());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const cv::Mat frame = TestFrame(c.width, c.rows, c.type, seed);
    XhMap a, b;
    XhStageStats sa, sb;
    reference.Run(frame, p, b, sb);
    for (XhStage& stage : fused) {
      SCOPED_TRACE(KernelsName(stage.kernels()));
      stage.Run(frame, p, a, sa);
      ExpectSameMaps(a, b);
      ExpectSameStats(sa, sb);
    }
    EXPECT_GT(sb.accepted_pixels, 0);
    EXPECT_EQ(sb.valid_pixels,
              sb.floor_pixels + sb.band_pixels + sb.out_of_range_pixels + sb.accepted_pixels);
    if (c.floor) {
      EXPECT_GT(sb.floor_pixels, sb.accepted_pixels);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Frames, UprightStageTest,
                         ::testing::Values(Case{640, 480, 20, CV_32FC1, true, true},
                                           Case{640, 480, 20, CV_8UC1, true, true},
                                           // Bands of one 32-column chunk and a width
                                           // of 5.5 64-byte steps: the chunk path and
                                           // the last chunk of the 64-pixel kernels.
                                           Case{352, 480, 11, CV_32FC1, true, true},
                                           Case{352, 480, 11, CV_8UC1, true, true},
                                           // KITTI's layout: bands of 15 and 16
                                           // columns, each one masked chunk.
                                           Case{1226, 480, 80, CV_32FC1, true, true},
                                           Case{1226, 480, 80, CV_8UC1, true, true},
                                           Case{333, 250, 7, CV_32FC1, true, true},
                                           Case{333, 250, 7, CV_8UC1, true, true},
                                           Case{640, 480, 20, CV_32FC1, false, true},
                                           Case{640, 480, 20, CV_8UC1, true, false},
                                           Case{101, 97, 5, CV_32FC1, false, false}));

// Every row holds the floats at and one step either side of its own floor,
// metric band and range bounds, and every special value: NaN of both signs,
// infinities, zeros, denormals, the largest floats. All kernels must
// classify each exactly as the reference stages do.
TEST(XhStageTest, BoundsAndSpecialValuesMatchReference) {
  const int width = 640, rows = 480;
  XhStageParams p = Params(width, rows, 20);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float denorm = std::numeric_limits<float>::denorm_min();
  const float max = std::numeric_limits<float>::max();
  cv::RNG rng(7);
  cv::Mat frame(rows, width, CV_32FC1);
  for (int v = 0; v < rows; ++v) {
    std::vector<float> values = {nan,
                                 -nan,
                                 inf,
                                 -inf,
                                 0.0f,
                                 -0.0f,
                                 denorm,
                                 -denorm,
                                 max,
                                 -max,
                                 std::numeric_limits<float>::min()};
    auto around = [&values, inf](double bound) {
      if (!std::isfinite(bound)) return;
      const float f = static_cast<float>(bound);
      values.push_back(f);
      values.push_back(std::nextafter(f, inf));
      values.push_back(std::nextafter(f, -inf));
    };
    const DisparityInterval floor = FloorDisparityInterval(p.floor, v);
    const DisparityInterval keep = MetricBandInterval(p.metric, v);
    for (const double b : {floor.lo, floor.hi, keep.lo, keep.hi}) around(b);
    around(p.layout.RangeLow());
    around(p.layout.RangeHigh());
    float* row = frame.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      row[u] = values[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(values.size())))];
    }
  }
  ReferenceXhStage reference;
  XhMap b;
  XhStageStats sb;
  reference.Run(frame, p, b, sb);
  EXPECT_GT(sb.accepted_pixels, 0);
  EXPECT_GT(sb.floor_pixels, 0);
  EXPECT_GT(sb.band_pixels, 0);
  EXPECT_GT(sb.out_of_range_pixels, 0);
  for (const Kernels kernels : kAllKernels) ExpectStageGives(kernels, frame, p, b, sb);
}

TEST(XhStageTest, EmptyRangeForBytesAcceptsNothing) {
  XhMapOptions o;
  o.band_count = 4;
  o.min_disparity_px = 300.0;  // above every 8-bit value
  o.max_disparity_px = 310.0;
  XhStageParams p = Params(64, 48, 4);
  p.layout = XhMapLayout(o, 64);
  cv::Mat frame(48, 64, CV_8UC1, cv::Scalar(200));
  XhStage stage;
  XhMap map;
  XhStageStats stats;
  stage.Run(frame, p, map, stats);
  EXPECT_EQ(map.TotalCount(), 0u);
  EXPECT_EQ(stats.accepted_pixels, 0);
}

TEST(XhStageTest, HandComputedRow) {
  // One band, bins 9..40; floor at row 300 is d in [FloorDisparityInterval].
  XhStageParams p = Params(32, 301, 1);
  p.metric.enabled = false;
  p.first_row = 300;
  const DisparityInterval floor = FloorDisparityInterval(p.floor, 300);
  cv::Mat frame(301, 32, CV_32FC1, cv::Scalar(0.0f));
  float* row = frame.ptr<float>(300);
  row[0] = static_cast<float>(0.5 * (floor.lo + floor.hi));  // floor
  row[1] = 25.2f;                                            // bin 16
  row[2] = 25.4f;                                            // bin 16
  row[3] = 8.4f;                                             // below the range
  row[4] = 40.6f;                                            // above the range
  row[5] = 9.0f;                                             // bin 0
  frame.at<float>(10, 7) = 25.0f;                            // skipped top row
  XhStage stage;
  XhMap map;
  XhStageStats stats;
  stage.Run(frame, p, map, stats);
  EXPECT_EQ(map.Count(0, 16), 2u);
  EXPECT_EQ(map.Count(0, 0), 1u);
  EXPECT_EQ(map.TotalCount(), 3u);
  EXPECT_NEAR(map.column_sum[16], 3.0, kPrecision);
  EXPECT_NEAR(map.disparity_sum[16], 25.2 + 25.4, 1e-5);
  EXPECT_EQ(stats.valid_pixels, 6);
  EXPECT_EQ(stats.floor_pixels, 1);
  EXPECT_EQ(stats.out_of_range_pixels, 2);
  EXPECT_EQ(stats.accepted_pixels, 3);
  EXPECT_EQ(stats.band_pixels, 0);
  // The floor pixel counts as free-space evidence at the row's floor bin.
  const int bin = p.layout.BinOf(static_cast<float>(FloorDisparityAtRow(p.floor, 300)));
  ASSERT_GE(bin, 0);
  EXPECT_EQ(map.floor_counts[bin], 1u);
}

TEST(XhStageTest, IdentityRotationTakesTheUprightPath) {
  XhStageParams p = Params(640, 480, 20);
  const cv::Mat frame = TestFrame(640, 480, CV_32FC1, 9);
  XhStage stage;
  XhMap upright, rotated;
  XhStageStats su, sr;
  stage.Run(frame, p, upright, su);
  p.rotate = true;
  p.rotation = RollCompensation(0.0005, 0.0, 319.5, 239.5);
  ASSERT_TRUE(IsIdentity(p.rotation, 640, 480));
  stage.Run(frame, p, rotated, sr);
  ExpectSameMaps(rotated, upright);
  ExpectSameStats(sr, su);
}

// Roll compensated row by row (fused) against rotate-then-classify
// (reference): both sample the same source pixel for every compensated
// pixel, so maps and counts are equal, with every kernel set.
class RotatedStageTest : public ::testing::TestWithParam<std::tuple<double, int, Kernels>> {};

TEST_P(RotatedStageTest, RowByRowCompensationEqualsRotatedImage) {
  const double angle = std::get<0>(GetParam());
  const int type = std::get<1>(GetParam());
  XhStageParams p = Params(640, 480, 20);
  p.rotate = true;
  p.rotation = RollCompensation(angle, 0.0, 319.5, 239.5);
  ASSERT_FALSE(IsIdentity(p.rotation, 640, 480));
  const cv::Mat frame = TestFrame(640, 480, type, 4);
  XhStage fused(std::get<2>(GetParam()));
  ReferenceXhStage reference;
  XhMap a, b;
  XhStageStats sa, sb;
  fused.Run(frame, p, a, sa);
  reference.Run(frame, p, b, sb);
  ASSERT_GT(sb.accepted_pixels, 1000);
  ExpectSameMaps(a, b);
  ExpectSameStats(sa, sb);
}

INSTANTIATE_TEST_SUITE_P(
    Angles, RotatedStageTest,
    ::testing::Combine(::testing::Values(0.0873, -0.0873, 0.26, -0.26, 0.02, 0.0025, 1.2, -1.5),
                       ::testing::Values(CV_32FC1, CV_8UC1), ::testing::ValuesIn(kAllKernels)));

// Frames whose values name the source column, then the source row: with
// one band per compensated column and one bin per value, each cell counts
// the pixels of one source column (row) that landed in one compensated
// column, and those counts equal the reference's.
TEST(XhStageTest, CompensatedPixelsComeFromTheReferencePixels) {
  constexpr int kWidth = 64;
  constexpr int kRows = 48;
  for (const bool by_row : {false, true}) {
    cv::Mat frame(kRows, kWidth, CV_32FC1);
    for (int v = 0; v < kRows; ++v) {
      for (int u = 0; u < kWidth; ++u) frame.at<float>(v, u) = 1.0f + (by_row ? v : u);
    }
    XhMapOptions o;
    o.band_count = kWidth;
    o.min_disparity_px = 1.0;
    o.max_disparity_px = 1.0 + kWidth;
    o.bin_width_px = 1.0;
    XhStageParams p;
    p.layout = XhMapLayout(o, kWidth);
    p.floor_enabled = false;
    p.rotate = true;
    for (const double angle : {0.3, -0.7, 0.05, -0.12}) {
      p.rotation = RollCompensation(angle, 0.0, 31.5, 23.5);
      for (const Kernels k : kAllKernels) {
        XhStage fused(k);
        ReferenceXhStage reference;
        XhMap a, b;
        XhStageStats sa, sb;
        fused.Run(frame, p, a, sa);
        reference.Run(frame, p, b, sb);
        ASSERT_GT(sb.accepted_pixels, kWidth * kRows / 2) << angle;
        ExpectSameMaps(a, b);
        ExpectSameStats(sa, sb);
      }
    }
  }
}

TEST(XhStageTest, RefusesWrongInput) {
  XhStageParams p = Params(64, 48, 4);
  XhStage stage;
  XhMap map;
  XhStageStats stats;
  EXPECT_THROW(stage.Run(cv::Mat(48, 64, CV_16UC1), p, map, stats), std::invalid_argument);
  EXPECT_THROW(stage.Run(cv::Mat(48, 65, CV_32FC1), p, map, stats), std::invalid_argument);
}

constexpr Kernels kEveryRequest[] = {Kernels::kBest, Kernels::kAvx512, Kernels::kAvx2,
                                     Kernels::kSse2, Kernels::kPortable};

// Position in the order fastest first (kBest before every set).
int Rank(Kernels k) {
  for (int i = 0; i < 5; ++i) {
    if (kEveryRequest[i] == k) return i;
  }
  return -1;
}

TEST(XhStageKernelsTest, ASetTheCpuRunsIsUsedWhenRequested) {
  ASSERT_FALSE(kAllKernels.empty());
  EXPECT_EQ(kAllKernels.back(), Kernels::kPortable);
  for (std::size_t i = 0; i < kAllKernels.size(); ++i) {
    const Kernels k = kAllKernels[i];
    SCOPED_TRACE(KernelsName(k));
    EXPECT_NE(k, Kernels::kBest);
    if (i > 0) {
      EXPECT_LT(Rank(kAllKernels[i - 1]), Rank(k));
    }
    EXPECT_EQ(ResolveKernels(k), k);
    EXPECT_EQ(XhStage(k).kernels(), k);
  }
  // kBest: the fastest set, or AVX2 where it measured as fast as AVX-512.
  const Kernels best = XhStage().kernels();
  EXPECT_EQ(XhStage(Kernels::kBest).kernels(), best);
  EXPECT_EQ(ResolveKernels(Kernels::kBest), best);
  if (kAllKernels.front() == Kernels::kAvx512) {
    EXPECT_TRUE(best == Kernels::kAvx512 || best == Kernels::kAvx2) << KernelsName(best);
  } else {
    EXPECT_EQ(best, kAllKernels.front());
  }
}

// AVX-512 is taken only when it measures clearly faster than AVX2.
TEST(XhStageKernelsTest, TheWiderSetMustBeClearlyFaster) {
  const double narrow = 100.0;
  const double edge = internal::kWideWinsBelow * narrow;
  EXPECT_EQ(internal::PickFaster(Kernels::kAvx512, edge - 0.01, Kernels::kAvx2, narrow),
            Kernels::kAvx512);
  EXPECT_EQ(internal::PickFaster(Kernels::kAvx512, edge + 0.01, Kernels::kAvx2, narrow),
            Kernels::kAvx2);
  EXPECT_EQ(internal::PickFaster(Kernels::kAvx512, narrow, Kernels::kAvx2, narrow), Kernels::kAvx2);
  EXPECT_EQ(internal::PickFaster(Kernels::kAvx512, 150.0, Kernels::kAvx2, narrow), Kernels::kAvx2);
}

// The measurement gives one of the two sets it compares, whichever the CPU
// runs faster (both give the same maps, EveryRequestGivesTheSameMap).
TEST(XhStageKernelsTest, TheMeasurementPicksOneOfTheTwo) {
  if (std::find(kAllKernels.begin(), kAllKernels.end(), Kernels::kAvx2) == kAllKernels.end()) {
    GTEST_SKIP() << "no AVX2 on this CPU";
  }
  const Kernels picked = internal::MeasureFaster(Kernels::kAvx2, Kernels::kSse2);
  EXPECT_TRUE(picked == Kernels::kAvx2 || picked == Kernels::kSse2) << KernelsName(picked);
  // AVX2 against the portable loops: several times faster on every CPU.
  EXPECT_EQ(internal::MeasureFaster(Kernels::kAvx2, Kernels::kPortable), Kernels::kAvx2);
}

// The sets are nested, so a set the CPU lacks is faster than all it runs.
TEST(XhStageKernelsTest, ASetTheCpuLacksGetsTheFastestItRuns) {
  for (const Kernels k : kEveryRequest) {
    SCOPED_TRACE(KernelsName(k));
    const Kernels used = XhStage(k).kernels();
    EXPECT_NE(std::find(kAllKernels.begin(), kAllKernels.end(), used), kAllKernels.end());
    EXPECT_GE(Rank(used), Rank(k));
    if (std::find(kAllKernels.begin(), kAllKernels.end(), k) == kAllKernels.end() &&
        k != Kernels::kBest) {
      EXPECT_EQ(used, kAllKernels.front());
    }
  }
}

// Every request on the same frames, upright and rolled: equal maps and
// counts.
TEST(XhStageKernelsTest, EveryRequestGivesTheSameMap) {
  for (const int type : {CV_32FC1, CV_8UC1}) {
    for (const bool rolled : {false, true}) {
      SCOPED_TRACE(::testing::Message()
                   << (type == CV_8UC1 ? "8-bit" : "float") << (rolled ? " rolled" : " upright"));
      XhStageParams p = Params(640, 480, 20);
      p.rotate = rolled;
      p.rotation = RollCompensation(0.0873, 0.0, 319.5, 239.5);
      const cv::Mat frame = TestFrame(640, 480, type, 5);
      XhMap expected;
      XhStageStats expected_stats;
      XhStage(Kernels::kPortable).Run(frame, p, expected, expected_stats);
      ASSERT_GT(expected_stats.accepted_pixels, 1000);
      for (const Kernels k : kEveryRequest) ExpectStageGives(k, frame, p, expected, expected_stats);
    }
  }
}

}  // namespace
}  // namespace xhmap::xh
