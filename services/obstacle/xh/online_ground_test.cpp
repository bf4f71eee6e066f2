#include "services/obstacle/xh/online_ground.h"

#include "services/obstacle/xh/demo_camera_testing.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-9;

TEST(OnlineGroundEstimatorTest, FitsEachFrame) {
  OnlineGroundOptions o;
  o.min_disparity_px = 9.0;
  o.max_disparity_px = 40.0;
  o.spread_rows = 7.0;
  OnlineGroundEstimator e(o);
  FloorBand band;
  ASSERT_TRUE(e.Estimate(DemoFloorFrame(2, CV_32FC1), band));
  EXPECT_NEAR(FloorRow(band, 9.0), FloorRow(DemoFloorBand(), 9.0), 0.7);
  EXPECT_NEAR(FloorRow(band, 40.0), FloorRow(DemoFloorBand(), 40.0), 0.7);
  EXPECT_NEAR(band.spread_rows, 7.0, kPrecision);
  ASSERT_TRUE(e.Estimate(DemoFloorFrame(3, CV_8UC1), band));
  EXPECT_NEAR(FloorRow(band, 30.0), FloorRow(DemoFloorBand(), 30.0), 0.7);
  FloorBand untouched = band;
  EXPECT_FALSE(e.Estimate(cv::Mat(480, 640, CV_32FC1, cv::Scalar(20.0f)), untouched));
  EXPECT_NEAR(untouched.base_row_px, band.base_row_px, kPrecision);
}

// The options it shares with calibration are checked as calibration checks
// them, named for this stage.
TEST(OnlineGroundEstimatorTest, RefusesUnusableOptions) {
  auto refusal = [](const OnlineGroundOptions& o) -> std::string {
    try {
      ValidateOnlineGroundOptions(o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(refusal(OnlineGroundOptions{}), "");
  using Change = void (*)(OnlineGroundOptions&);
  const std::pair<Change, const char*> cases[] = {
      {[](OnlineGroundOptions& o) { o.max_disparity_px = std::numeric_limits<double>::infinity(); },
       "online ground: max_disparity_px must be above min_disparity_px"},
      {[](OnlineGroundOptions& o) { o.max_disparity_px = 400.0; },
       "online ground: at most 256 levels"},
      {[](OnlineGroundOptions& o) { o.min_inlier_levels = 1; },
       "online ground: min_inlier_levels must be at least 2"},
      {[](OnlineGroundOptions& o) { o.column_step = 0; },
       "online ground: column_step must be at least 1"},
      {[](OnlineGroundOptions& o) { o.spread_rows = -1.0; },
       "online ground: spread_rows must be >= 0"},
  };
  for (const auto& [change, message] : cases) {
    OnlineGroundOptions o;
    change(o);
    EXPECT_EQ(refusal(o), message);
  }
  OnlineGroundOptions o;
  o.spread_rows = -1.0;
  EXPECT_THROW(OnlineGroundEstimator{o}, std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::xh
