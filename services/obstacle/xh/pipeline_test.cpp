#include "services/obstacle/xh/pipeline.h"

#include "services/obstacle/xh/demo_camera_testing.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "services/common/testing/allocation_counter.h"

namespace xhmap::xh {
namespace {

PipelineOptions Options(FloorMode mode) {
  PipelineOptions o;
  o.camera_height_m = 0.6;
  o.floor_mode = mode;
  o.calibration.band = DemoFloorBand();
  o.calibration.pitch_rad = 0.1;
  o.online.min_disparity_px = 9.0;
  o.online.max_disparity_px = 40.0;
  return o;
}

// Floor with one block 2.4 m ahead (d = 24.3) right of the axis.
cv::Mat Frame(int type) { return DemoBlockFrame(type, 0.1); }

TEST(PipelineTest, FindsTheBlock) {
  for (const int type : {CV_32FC1, CV_8UC1}) {
    Pipeline p(Options(FloorMode::kCalibrated));
    const PipelineResult& r = p.Process(Frame(type), DemoGeometry(), geometry::RollPitch{0.0, 0.1});
    ASSERT_EQ(r.detections.size(), 1u);
    const Detection& d = r.detections[0];
    const double z = 486.0 * 0.12 / 24.3;
    EXPECT_NEAR(d.depth_m, z, 0.05);
    EXPECT_NEAR(d.u_px, 439.5, 2.0);
    EXPECT_LT(d.y_m, 0.0);  // right of the robot
    EXPECT_NEAR(d.width_m, 80.0 * z / 486.0, 0.1);
    EXPECT_TRUE(r.stats.floor_removed);
    EXPECT_GT(r.stats.pixels.floor_pixels, 100000);
    EXPECT_EQ(r.grid.data.size(), 80u * 80u);
    int col = 0, row = 0;
    ASSERT_TRUE(r.grid.CellOf(d.x_m, d.y_m, col, row));
    EXPECT_GE(r.grid.At(col, row), grid::kOccupancyObstacleMin);
    ASSERT_TRUE(r.grid.CellOf(1.6, 0.0, col, row));  // floor straight ahead
    EXPECT_EQ(r.grid.At(col, row), grid::kOccupancyFree);
  }
}

TEST(PipelineTest, ReferenceStagesGiveTheSameResult) {
  PipelineOptions o = Options(FloorMode::kCalibrated);
  Pipeline fused(o);
  o.reference_stages = true;
  Pipeline reference(o);
  const cv::Mat frame = Frame(CV_32FC1);
  const PipelineResult a = fused.Process(frame, DemoGeometry(), geometry::RollPitch{0.0, 0.12});
  const PipelineResult& b =
      reference.Process(frame, DemoGeometry(), geometry::RollPitch{0.0, 0.12});
  EXPECT_EQ(a.xh_map.counts, b.xh_map.counts);
  EXPECT_EQ(a.xh_map.floor_counts, b.xh_map.floor_counts);
  EXPECT_EQ(a.grid.data, b.grid.data);
  ASSERT_EQ(a.detections.size(), b.detections.size());
}

TEST(PipelineTest, OnlineModeEstimatesTheFloor) {
  Pipeline p(Options(FloorMode::kOnline));
  const PipelineResult& r =
      p.Process(Frame(CV_32FC1), DemoGeometry(), geometry::RollPitch{0.0, 0.1});
  EXPECT_TRUE(r.stats.ground_estimated);
  EXPECT_TRUE(r.stats.floor_removed);
  EXPECT_NEAR(FloorRow(r.stats.floor, 30.0), FloorRow(DemoFloorBand(), 30.0), 1.0);
  EXPECT_EQ(r.detections.size(), 1u);
}

TEST(PipelineTest, ProfileModeFollowsTheFloor) {
  for (const int type : {CV_32FC1, CV_8UC1}) {
    Pipeline p(Options(FloorMode::kProfile));
    const PipelineResult& r = p.Process(Frame(type), DemoGeometry(), geometry::RollPitch{0.0, 0.1});
    EXPECT_TRUE(r.stats.floor_removed);
    EXPECT_GT(r.stats.profile_segments, 5);
    EXPECT_GT(r.stats.ground_seen_to_m, 5.0);
    ASSERT_EQ(r.detections.size(), 1u);
    EXPECT_NEAR(r.detections[0].depth_m, 486.0 * 0.12 / 24.3, 0.05);
    int col = 0, row = 0;
    ASSERT_TRUE(r.grid.CellOf(1.6, 0.0, col, row));
    EXPECT_EQ(r.grid.At(col, row), grid::kOccupancyFree);
    // The fused pass and the reference stages agree on the profile's rows.
    PipelineOptions o = Options(FloorMode::kProfile);
    o.reference_stages = true;
    Pipeline reference(o);
    reference.Process(Frame(type), DemoGeometry(), geometry::RollPitch{0.0, 0.1});
    const PipelineResult& b =
        reference.Process(Frame(type), DemoGeometry(), geometry::RollPitch{0.03, 0.1});
    const PipelineResult a = p.Process(Frame(type), DemoGeometry(), geometry::RollPitch{0.03, 0.1});
    EXPECT_EQ(a.xh_map.counts, b.xh_map.counts);
    EXPECT_EQ(a.xh_map.floor_counts, b.xh_map.floor_counts);
  }
}

TEST(PipelineTest, PitchMovesTheCalibratedBand) {
  Pipeline p(Options(FloorMode::kCalibrated));
  const PipelineResult& r =
      p.Process(Frame(CV_32FC1), DemoGeometry(), geometry::RollPitch{0.0, 0.15});
  EXPECT_NEAR(FloorRow(r.stats.floor, 9.0) - FloorRow(DemoFloorBand(), 9.0),
              -486.0 * (std::tan(0.15) - std::tan(0.1)), 0.5);
}

TEST(PipelineTest, ProcessDoesNotAllocateAfterTheFirstFrame) {
  for (const FloorMode mode :
       {FloorMode::kCalibrated, FloorMode::kProfile, FloorMode::kOnline, FloorMode::kNone}) {
    for (const int type : {CV_32FC1, CV_8UC1}) {
      Pipeline p(Options(mode));
      const cv::Mat frame = Frame(type);
      p.Process(frame, DemoGeometry(), geometry::RollPitch{0.0, 0.1});
      long allocations = 0;
      {
        const xhmap::testing::CountAllocations counter;
        for (const double roll : {0.0, 0.05, -0.1}) {
          for (const double pitch : {0.1, 0.12, 0.05})
            p.Process(frame, DemoGeometry(), geometry::RollPitch{roll, pitch});
        }
        allocations = counter.count();
      }
      EXPECT_EQ(allocations, 0) << "mode " << static_cast<int>(mode) << " type " << type;
    }
  }
}

TEST(PipelineTest, RefusesBadFramesAndOptions) {
  Pipeline p(Options(FloorMode::kCalibrated));
  const cv::Mat frame = Frame(CV_32FC1);
  EXPECT_THROW(p.Process(cv::Mat(), DemoGeometry(), geometry::RollPitch{}), std::invalid_argument);
  EXPECT_THROW(p.Process(cv::Mat(480, 640, CV_16UC1), DemoGeometry(), geometry::RollPitch{}),
               std::invalid_argument);
  EXPECT_THROW(
      p.Process(frame, geometry::StereoIntrinsics{0.0, 0.12, 319.5, 239.5}, geometry::RollPitch{}),
      std::invalid_argument);
  EXPECT_THROW(p.Process(frame, DemoGeometry(), geometry::RollPitch{std::nan(""), 0.0}),
               std::invalid_argument);
  PipelineOptions o = Options(FloorMode::kCalibrated);
  o.calibration.band.increment_rows_per_px = -1.0;
  EXPECT_THROW(Pipeline{o}, std::invalid_argument);
  o = Options(FloorMode::kCalibrated);
  o.height_band.min_height_m = 3.0;
  EXPECT_THROW(Pipeline{o}, std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::xh
