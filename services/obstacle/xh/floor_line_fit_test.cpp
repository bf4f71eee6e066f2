#include "services/obstacle/xh/floor_line_fit.h"

#include <vector>

#include <gtest/gtest.h>

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-9;

TEST(FitFloorLineTest, RecoversTheLineDespiteOutliers) {
  std::vector<LevelPoint> points;
  for (int d = 10; d <= 30; ++d)
    points.push_back({double(d), 100.0 + 5.0 * (d - 10), 100.0, false});
  // A wall: several levels whose peak sits far above the floor row.
  for (int d = 12; d <= 17; ++d) points[d - 10].row_px -= 40.0 + d;
  points.push_back({31.0, 20.0, 100.0, false});
  const LineFit fit = FitFloorLine(points, 10.0, 2.0, 0.1, 100.0);
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.inliers, 15);
  EXPECT_NEAR(fit.base_row_px, 100.0, kPrecision);
  EXPECT_NEAR(fit.increment_rows_per_px, 5.0, kPrecision);
  EXPECT_NEAR(fit.rms_residual_rows, 0.0, kPrecision);
  EXPECT_FALSE(points[3].inlier);
  EXPECT_TRUE(points[10].inlier);
  EXPECT_FALSE(points.back().inlier);
}

TEST(FitFloorLineTest, RefusesImplausibleSlopes) {
  // A ceiling: rows decrease with disparity.
  std::vector<LevelPoint> points;
  for (int d = 10; d <= 20; ++d) points.push_back({double(d), 300.0 - 4.0 * d, 10.0, false});
  EXPECT_FALSE(FitFloorLine(points, 10.0, 2.0, 0.1, 100.0).ok);
  std::vector<LevelPoint> one = {{10.0, 5.0, 1.0, false}};
  EXPECT_FALSE(FitFloorLine(one, 10.0, 2.0, 0.1, 100.0).ok);
}

}  // namespace
}  // namespace xhmap::xh
