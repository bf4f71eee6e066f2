#include "services/obstacle/frame_processor.h"

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"
#include "services/common/testing/allocation_counter.h"

#include "services/common/geometry/orientation.h"
#include "services/common/service/diagnostics.h"

namespace xhmap::obstacle {
namespace {

using xhmap::testing::CountAllocations;

constexpr double kPrecision = 1e-9;
constexpr double kPitchRad = 0.1;  // the demo camera's mounting
constexpr double kDegree = geometry::kRadPerDeg;

// The demo camera of config/pipeline.yaml: 640x480, f 486 px, B 0.12 m,
// 0.6 m up, pitched 0.1 rad, with its exact floor band.
xh::FloorBand DemoBand() {
  xh::FloorBand b;
  b.reference_disparity_px = 9.0;
  b.base_row_px = 239.5 - 486.0 * std::tan(kPitchRad) + 9.0 * 0.6 / (0.12 * std::cos(kPitchRad));
  b.increment_rows_per_px = 0.6 / (0.12 * std::cos(kPitchRad));
  b.spread_rows = 6.0;
  return b;
}

ObstacleServiceOptions Options() {
  ObstacleServiceOptions o;
  o.frame_id = "base_link";
  o.tilt_timeout_s = 0.5;
  o.pipeline.camera_height_m = 0.6;
  o.pipeline.calibration.band = DemoBand();
  o.pipeline.calibration.roll_rad = 0.0;
  o.pipeline.calibration.pitch_rad = kPitchRad;
  return o;
}

struct Block {
  int u0, u1, v0, v1;  // [px] columns [u0, u1), rows [v0, v1)
  double d_px;
};

// Box A: 2.4 m ahead, right of the axis (u 400..480). Box B: 3.89 m ahead,
// left (u 120..180). Both stand on the floor, below the top third.
const Block kBoxA{400, 480, 150, 300, 24.3};
const Block kBoxB{120, 180, 170, 262, 15.0};

// The exact floor of the demo camera with matcher noise, and blocks.
cv::Mat Frame(const std::vector<Block>& blocks, int seed) {
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  const xh::FloorBand floor = DemoBand();
  cv::Mat f(480, 640, CV_32FC1);
  for (int v = 0; v < f.rows; ++v) {
    const double floor_d =
        floor.reference_disparity_px + (v - floor.base_row_px) / floor.increment_rows_per_px;
    for (int u = 0; u < f.cols; ++u) {
      double d = floor_d > 0.5 ? floor_d + rng.gaussian(0.15) : 0.0;
      for (const auto& b : blocks) {
        if (u >= b.u0 && u < b.u1 && v >= b.v0 && v < b.v1) d = b.d_px + rng.gaussian(0.1);
      }
      f.at<float>(v, u) = static_cast<float>(d);
    }
  }
  return f;
}

geometry::StereoIntrinsics Geometry() {
  return geometry::StereoIntrinsics{486.0, 0.12, 319.5, 239.5};
}

int OccupiedCells(const nav_msgs::msg::dds_::OccupancyGrid_& g) {
  int n = 0;
  for (const auto v : g.data()) n += static_cast<std::int8_t>(v) >= 50 ? 1 : 0;
  return n;
}

// Confirmed track nearest (x, y) in base_link, or -1.
int TrackNear(const xhmap_msgs::msg::dds_::ObstacleArray_& a, double x, double y, double tol_m) {
  for (std::size_t i = 0; i < a.obstacles().size(); ++i) {
    const auto& p = a.obstacles()[i].position();
    if (std::hypot(p.x() - x, p.y() - y) < tol_m) return static_cast<int>(i);
  }
  return -1;
}

TEST(AllocationCounterTest, SeesNewMallocAndOpenCv) {
  // The proof below means nothing unless the hook sees every route.
  // Results go to a volatile so the compiler cannot drop the allocations.
  static volatile std::uintptr_t sink = 0;
  {
    CountAllocations c;
    std::vector<int> v(100);
    sink = sink + reinterpret_cast<std::uintptr_t>(v.data());
    EXPECT_GE(c.count(), 1);
  }
  {
    CountAllocations c;
    void* p = std::malloc(64);
    sink = sink + reinterpret_cast<std::uintptr_t>(p);
    std::free(p);
    EXPECT_EQ(c.count(), 1);
  }
  {
    CountAllocations c;
    cv::Mat m(10, 10, CV_32FC1);
    sink = sink + reinterpret_cast<std::uintptr_t>(m.data);
    EXPECT_GE(c.count(), 1);
  }
}

// A DisparityImage as the camera service publishes it (32FC1).
stereo_msgs::msg::dds_::DisparityImage_ DisparityMessage(const cv::Mat& frame) {
  stereo_msgs::msg::dds_::DisparityImage_ m;
  m.header().frame_id("stereo_left");
  m.image().width(static_cast<std::uint32_t>(frame.cols));
  m.image().height(static_cast<std::uint32_t>(frame.rows));
  m.image().encoding("32FC1");
  m.image().step(static_cast<std::uint32_t>(frame.cols * 4));
  m.image().data().assign(frame.datastart, frame.dataend);
  m.f(486.0f);
  m.t(0.12f);
  m.min_disparity(0.0f);
  m.max_disparity(64.0f);
  return m;
}

// The node's per-frame path without the DDS take: each IMU sample and
// frame is validated as DrainImu and TakeFrame do, then processed.
TEST(FrameProcessorTest, NoAllocationPerFrameAfterWarmUp) {
  ObstacleServiceOptions options = Options();
  options.publish_disc_map = true;
  FrameProcessor processor(options);
  // Messages made before counting: box A alone for the warm-up, boxes A and
  // B in the counted frames, so a track is born and confirmed while counting
  // (the tracks sequence must not grow).
  std::vector<stereo_msgs::msg::dds_::DisparityImage_> warm, counted;
  for (int i = 0; i < 3; ++i) warm.push_back(DisparityMessage(Frame({kBoxA}, i)));
  for (int i = 0; i < 4; ++i) counted.push_back(DisparityMessage(Frame({kBoxA, kBoxB}, 10 + i)));
  sensor_msgs::msg::dds_::Imu_ imu;
  imu.header().frame_id("base_link");

  constexpr double kFramePeriodS = 0.1;
  constexpr int kImuPerFrame = 5;  // 50 Hz
  double t = 1000.0;
  int frame = 0, bad = 0;
  // Roll swinging +-1 degree about level, pitch about the mounting. The IMU
  // goes silent for frames 20..34; from frame 24 its last sample is more
  // than 0.5 s old (stale: the calibrated tilt is used).
  auto step = [&](stereo_msgs::msg::dds_::DisparityImage_& msg) {
    if (frame < 20 || frame >= 35) {
      for (int k = kImuPerFrame; k > 0; --k) {
        const double s = t - k * kFramePeriodS / kImuPerFrame;
        const Eigen::Quaterniond q = geometry::OrientationFromRollPitch(std::sin(0.7 * s) * kDegree,
                                                                        kPitchRad + 0.2 * kDegree);
        service::SetStamp(imu.header().stamp(), s);
        imu.orientation().w(q.w());
        imu.orientation().x(q.x());
        imu.orientation().y(q.y());
        imu.orientation().z(q.z());
        double stamp = 0.0;
        geometry::RollPitch tilt;
        if (StampSeconds(imu.header().stamp(), stamp) != BadSample::kNone ||
            TiltFromImu(imu, tilt) != BadSample::kNone) {
          ++bad;
          continue;
        }
        processor.AddTilt(stamp, tilt);
      }
    }
    service::SetStamp(msg.header().stamp(), t);
    t += kFramePeriodS;
    ++frame;
    cv::Mat view;
    geometry::StereoIntrinsics geometry;
    double stamp = 0.0;
    if (ViewDisparity(msg, options.cx_px, options.cy_px, view, geometry) != BadSample::kNone ||
        StampSeconds(msg.header().stamp(), stamp) != BadSample::kNone) {
      ++bad;
      return FrameOutcome::kRefused;
    }
    return processor.Process(view, geometry, stamp);
  };
  constexpr int kWarmUpFrames = 6;
  for (int i = 0; i < kWarmUpFrames; ++i) {
    ASSERT_EQ(step(warm[i % warm.size()]), FrameOutcome::kPublished);
  }
  ASSERT_EQ(processor.tracks_message().obstacles().size(), 1u) << "box A is tracked";

  constexpr int kCountedFrames = 50;
  long allocations = 0;
  int published = 0, live = 0, stale = 0, max_tracks = 0;
  double max_roll_residual_rad = 0.0;
  {
    CountAllocations counter;
    for (int i = 0; i < kCountedFrames; ++i) {
      published += step(counted[i % counted.size()]) == FrameOutcome::kPublished ? 1 : 0;
      (processor.tilt().live ? live : stale) += 1;
      const int tracks = static_cast<int>(processor.tracks_message().obstacles().size());
      max_tracks = tracks > max_tracks ? tracks : max_tracks;
      const double r = std::abs(processor.roll_residual_rad());
      max_roll_residual_rad = r > max_roll_residual_rad ? r : max_roll_residual_rad;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCountedFrames << " frames";

  // The counted frames did the full work.
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(published, kCountedFrames);
  EXPECT_EQ(stale, 11);
  EXPECT_EQ(live, kCountedFrames - 11);
  // The frames are level: the floor took the IMU's swing back.
  EXPECT_GT(max_roll_residual_rad, 0.5 * kDegree) << "the floor measured the roll";
  EXPECT_EQ(max_tracks, 2);
  const auto& tracks = processor.tracks_message();
  ASSERT_EQ(tracks.obstacles().size(), 2u);
  // base_link track positions: x = Z, y = -X of the optical frame.
  EXPECT_GE(TrackNear(tracks, 2.4, -(440 - 319.5) * 2.4 / 486.0, 0.3), 0) << "box A";
  EXPECT_GE(TrackNear(tracks, 3.888, -(150 - 319.5) * 3.888 / 486.0, 0.3), 0) << "box B";
  EXPECT_GT(OccupiedCells(processor.grid_message()), 0);
  EXPECT_EQ(processor.grid_message().header().frame_id(), "base_link");
  // The disc map of the last frame: both boxes drawn.
  EXPECT_EQ(processor.disc_map_message().encoding(), "mono8");
  EXPECT_EQ(processor.disc_map_message().data().size(), processor.disc_map().total());
  EXPECT_GT(cv::countNonZero(processor.disc_map() == pictures::kDiscMapDisc), 0);
  // Two boxes, both alive: two births at least, and births - deaths live.
  EXPECT_GE(processor.track_births(), 2u);
  EXPECT_EQ(processor.track_births() - processor.track_deaths(), processor.tracks().size());
}

TEST(FrameProcessorTest, FillsTheMessagesOfTheFrame) {
  FrameProcessor processor(Options());
  const cv::Mat disparity = Frame({kBoxA}, 1);
  processor.AddTilt(99.95, geometry::RollPitch{2.0 * kDegree, kPitchRad});
  ASSERT_EQ(processor.Process(disparity, Geometry(), 100.25), FrameOutcome::kPublished);

  const auto& grid = processor.grid_message();
  EXPECT_EQ(grid.header().frame_id(), "base_link");
  EXPECT_EQ(grid.header().stamp().sec(), 100);
  EXPECT_NEAR(grid.header().stamp().nanosec(), 250000000u, 1.0);
  EXPECT_EQ(grid.info().width(), 80u);
  EXPECT_EQ(grid.info().height(), 80u);
  EXPECT_EQ(grid.data().size(), 80u * 80u);
  EXPECT_NEAR(grid.info().origin().position().y(), -4.0, kPrecision);
  EXPECT_GT(OccupiedCells(grid), 0);

  const auto& xh_map = processor.xhmap_message();
  EXPECT_EQ(xh_map.bands(), 20u);
  EXPECT_EQ(xh_map.bins(), 32u);
  EXPECT_EQ(xh_map.counts().size(), 20u * 32u);
  EXPECT_EQ(xh_map.header().stamp().sec(), 100);

  // The tilt it ran on: the IMU sample 0.3 s before, 2 degrees of roll
  // against a level calibration.
  EXPECT_TRUE(processor.tilt().live);
  EXPECT_NEAR(processor.tilt().age_s, 0.3, 1e-6);
  // The frame itself is level: its floor takes the 2 degrees back.
  EXPECT_TRUE(processor.roll_from_floor());
  EXPECT_NEAR(processor.roll_residual_rad(), -2.0 * kDegree, 0.1 * kDegree);
  EXPECT_NEAR(processor.roll_compensation_rad(), 0.0, 0.1 * kDegree);
  // Without floor roll the IMU's roll is compensated as it is.
  ObstacleServiceOptions imu_only = Options();
  imu_only.pipeline.floor_roll.enabled = false;
  FrameProcessor imu(imu_only);
  imu.AddTilt(99.95, geometry::RollPitch{2.0 * kDegree, kPitchRad});
  ASSERT_EQ(imu.Process(disparity, Geometry(), 100.25), FrameOutcome::kPublished);
  EXPECT_FALSE(imu.roll_from_floor());
  EXPECT_EQ(imu.roll_residual_rad(), 0.0);
  EXPECT_NEAR(imu.roll_compensation_rad(), 2.0 * kDegree, kPrecision);
  EXPECT_EQ(processor.frames(), 1u);
  EXPECT_EQ(processor.stale_tilt_frames(), 0u);
  // One detection, not yet a confirmed track.
  EXPECT_EQ(processor.tracks_message().obstacles().size(), 0u);
  EXPECT_EQ(processor.tracks_message().header().stamp().sec(), 100);
}

TEST(FrameProcessorTest, StaleTiltRunsOnTheCalibratedTilt) {
  ObstacleServiceOptions o = Options();
  o.pipeline.calibration.roll_rad = 1.5 * kDegree;
  FrameProcessor processor(o);
  processor.AddTilt(99.0, geometry::RollPitch{4.0 * kDegree, kPitchRad});  // 1 s old: stale
  ASSERT_EQ(processor.Process(Frame({}, 2), Geometry(), 100.0), FrameOutcome::kPublished);
  EXPECT_FALSE(processor.tilt().live);
  EXPECT_NEAR(processor.tilt().age_s, 1.0, 1e-9);
  EXPECT_NEAR(processor.tilt().tilt.roll_rad, 1.5 * kDegree, kPrecision);
  EXPECT_NEAR(processor.tilt().tilt.pitch_rad, kPitchRad, kPrecision);
  EXPECT_NEAR(processor.roll_compensation_rad(), 0.0, kPrecision);
  EXPECT_EQ(processor.stale_tilt_frames(), 1u);
}

TEST(FrameProcessorTest, DisabledMessagesAreLeftEmpty) {
  ObstacleServiceOptions o = Options();
  o.publish_xhmap = false;
  o.publish_tracks = false;
  FrameProcessor processor(o);
  ASSERT_EQ(processor.Process(Frame({kBoxA}, 3), Geometry(), 100.0), FrameOutcome::kPublished);
  EXPECT_EQ(processor.grid_message().data().size(), 80u * 80u);
  EXPECT_EQ(processor.xhmap_message().counts().size(), 0u);
  EXPECT_EQ(processor.tracks_message().header().stamp().sec(), 0);
  EXPECT_EQ(processor.disc_map_message().data().size(), 0u);  // publish_disc_map is off
}

TEST(FrameProcessorTest, RefusedFrameLeavesTheMessages) {
  FrameProcessor processor(Options());
  ASSERT_EQ(processor.Process(Frame({kBoxA}, 4), Geometry(), 100.0), FrameOutcome::kPublished);
  geometry::StereoIntrinsics bad = Geometry();
  bad.baseline_m = 0.0;
  EXPECT_EQ(processor.Process(Frame({kBoxA}, 5), bad, 101.0), FrameOutcome::kRefused);
  EXPECT_FALSE(processor.refusal().empty());
  EXPECT_EQ(processor.refused_frames(), 1u);
  EXPECT_EQ(processor.frames(), 1u);
  EXPECT_EQ(processor.grid_message().header().stamp().sec(), 100);
}

TEST(FrameProcessorTest, TrackerRefusesTimeGoingBack) {
  FrameProcessor processor(Options());
  const cv::Mat disparity = Frame({kBoxA}, 6);
  ASSERT_EQ(processor.Process(disparity, Geometry(), 100.0), FrameOutcome::kPublished);
  ASSERT_EQ(processor.Process(disparity, Geometry(), 99.0), FrameOutcome::kPublished);
  EXPECT_EQ(processor.tracker_result().status, tracking::FrameStatus::kTimeWentBack);
  EXPECT_EQ(processor.tracker_refused_frames(), 1u);
  EXPECT_EQ(processor.tracker_resets(), 0u);
}

TEST(FrameProcessorTest, TrackerStartsAgainAfterALargeJumpBack) {
  FrameProcessor processor(Options());
  const cv::Mat disparity = Frame({kBoxA}, 6);
  ASSERT_EQ(processor.Process(disparity, Geometry(), 2147483647.0), FrameOutcome::kPublished);
  ASSERT_EQ(processor.Process(disparity, Geometry(), 100.0), FrameOutcome::kPublished);
  EXPECT_EQ(processor.tracker_result().status, tracking::FrameStatus::kOk);
  EXPECT_EQ(processor.tracker_resets(), 1u);
  ASSERT_EQ(processor.Process(disparity, Geometry(), 100.1), FrameOutcome::kPublished);
  EXPECT_EQ(processor.tracker_result().status, tracking::FrameStatus::kOk);
  EXPECT_EQ(processor.tracker_refused_frames(), 0u);
}

// The shipped bounds: XH map bins from 9 px wide 1 px, calibration levels
// from 9 px wide 1 px: 8.5 px, one float step down; online mode adds its fit.
TEST(LowestCountedDisparityTest, LowestEdgeOfEveryStageThatCounts) {
  ObstacleServiceOptions o;
  o.pipeline.xh_map.min_disparity_px = 9.0;
  o.pipeline.xh_map.bin_width_px = 1.0;
  o.calibration.fit.min_disparity_px = 9.0;
  o.calibration.fit.level_width_px = 1.0;
  o.pipeline.floor_mode = xh::FloorMode::kCalibrated;
  o.pipeline.online.min_disparity_px = 4.0;
  EXPECT_EQ(LowestCountedDisparityPx(o), std::nextafter(8.5f, 0.0f));
  EXPECT_LT(LowestCountedDisparityPx(o), 8.5);
  o.pipeline.floor_mode = xh::FloorMode::kOnline;
  EXPECT_EQ(LowestCountedDisparityPx(o), std::nextafter(3.5f, 0.0f));
  o.calibration.fit.min_disparity_px = 2.0;
  EXPECT_EQ(LowestCountedDisparityPx(o), std::nextafter(1.5f, 0.0f));
}

}  // namespace
}  // namespace xhmap::obstacle
