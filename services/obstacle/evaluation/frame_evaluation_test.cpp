#include "services/obstacle/evaluation/frame_evaluation.h"

#include <gtest/gtest.h>

namespace xhmap::evaluation {
namespace {

constexpr double kHeightM = 1.6;
const geometry::StereoIntrinsics kCamera{700.0, 0.5, 300.0, 100.0};

// A level camera over a flat floor, with a wall 0.5 m .. 1.6 m high and
// 2 m wide straight ahead at 8 m (disparity 43.75 px).
cv::Mat Scene() {
  cv::Mat d(240, 600, CV_32FC1, cv::Scalar(0.0f));
  const double fb = kCamera.focal_px * kCamera.baseline_m;
  const double wall_d = fb / 8.0;
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) {
      const double lateral = (u - kCamera.cx_px) * 8.0 / kCamera.focal_px;
      const double height = kHeightM - (v - kCamera.cy_px) * 8.0 / kCamera.focal_px;
      if (std::abs(lateral) <= 1.0 && height >= 0.5 && height <= 1.6) {
        d.at<float>(v, u) = static_cast<float>(wall_d);
      } else if (v > kCamera.cy_px + 2) {
        const double floor_d = kCamera.baseline_m * (v - kCamera.cy_px) / kHeightM;
        if (floor_d < wall_d || std::abs(lateral) > 1.0) d.at<float>(v, u) = floor_d;
      }
    }
  }
  return d;
}

xh::PipelineOptions Pipeline() {
  xh::PipelineOptions o;
  o.camera_height_m = kHeightM;
  o.floor_mode = xh::FloorMode::kOnline;
  o.xh_map.band_count = 30;
  o.xh_map.min_disparity_px = 10.0;
  o.xh_map.max_disparity_px = 60.0;
  o.online.min_disparity_px = 10.0;
  o.online.max_disparity_px = 60.0;
  o.height_band.top_fraction = 0.0;
  o.height_band.metric_enabled = true;
  o.height_band.min_height_m = 0.3;
  o.height_band.max_height_m = 2.0;
  o.grid.resolution_m = 0.5;
  o.grid.width_cells = 30;
  o.grid.height_cells = 20;
  o.grid.origin_x_m = 0.0;
  o.grid.origin_y_m = -5.0;
  return o;
}

EvaluationOptions Options() {
  EvaluationOptions o;
  o.camera = kCamera;
  o.floor.min_disparity_px = 10.0;
  o.floor.max_disparity_px = 60.0;
  o.tolerance_cells = 1;
  return o;
}

TEST(EvaluateFrameTest, WallFoundOnTheFittedFloorAndInTheGrid) {
  const cv::Mat scene = Scene();
  const FrameEvaluation e = EvaluateFrame(scene, scene, Pipeline(), Options());
  EXPECT_NEAR(e.road.plane.offset_m, kHeightM, 1e-3);
  EXPECT_NEAR(e.road.plane.normal.y(), -1.0, 1e-6);
  ASSERT_TRUE(e.matched_floor.from_frame) << e.matched_floor.why_not;
  EXPECT_NEAR(e.matched_floor.camera_height_m, kHeightM, 0.05);
  EXPECT_NEAR(e.matched_floor.pitch_rad, 0.0, 0.01);
  // The wall is 4 cells wide at x = 8 m: in the near bin only.
  ASSERT_EQ(e.matched.size(), 2u);
  EXPECT_GE(e.matched[0].reference, 4);
  EXPECT_EQ(e.matched[1].reference, 0);
  EXPECT_GT(e.matched[0].occupied, 0);
  EXPECT_DOUBLE_EQ(e.matched[0].Precision(), 1.0);
  EXPECT_DOUBLE_EQ(e.matched[0].Recall(), 1.0);
  EXPECT_EQ(e.matched[1].occupied, 0);
  EXPECT_NE(FormatScores("f", e).find("f matched  0-10 m  precision 1.000"), std::string::npos)
      << FormatScores("f", e);
}

TEST(EvaluateFrameTest, RefusesFramesOfDifferentSizes) {
  const cv::Mat scene = Scene();
  EXPECT_THROW(EvaluateFrame(scene, scene(cv::Rect(0, 0, 300, 240)).clone(), Pipeline(), Options()),
               std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::evaluation
