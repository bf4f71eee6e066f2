#include "services/obstacle/tracking/occlusion.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "services/obstacle/tracking/tracker.h"

namespace xhmap::tracking {
namespace {

constexpr double kFocalPx = 486.0;
constexpr double kBaselineM = 0.12;
constexpr double kFb = kFocalPx * kBaselineM;

double DisparityAt(double z_m) { return kFb / z_m; }

// A track 2.916 m ahead (d = 20 px) at column 300, 0.5 m wide (41.7 px
// either side), 0.3 m deep.
const ImageFootprint kTrack{300.0, 20.0, 0.5, 0.3};
constexpr double kSlackM = 0.1;

Cover CoverBy(const ImageFootprint& detection) {
  return CoverOf(detection, kTrack, kFocalPx, kBaselineM, kSlackM);
}

TEST(OcclusionTest, ColumnsOverlapUpToTheTwoHalfWidths) {
  // A nearer detection (d = 30 px) 0.5 m wide: 62.5 px either side; with
  // the track's 41.67 px the centres may be 104.17 px apart.
  EXPECT_EQ(CoverBy({300.0 + 104.1, 30.0, 0.5, 0.3}), Cover::kInFront);
  EXPECT_EQ(CoverBy({300.0 - 104.1, 30.0, 0.5, 0.3}), Cover::kInFront);
  EXPECT_EQ(CoverBy({300.0 + 104.2, 30.0, 0.5, 0.3}), Cover::kNone);
  EXPECT_EQ(CoverBy({300.0 - 104.2, 30.0, 0.5, 0.3}), Cover::kNone);
}

TEST(OcclusionTest, DepthsOverlapUpToHalfTheExtentsAndTheSlack) {
  // Half of 0.3 + 0.3 plus 0.1 m of slack: 0.4 m either way.
  const double z = kFb / kTrack.d_px;
  EXPECT_EQ(CoverBy({300.0, 20.0, 0.5, 0.3}), Cover::kSameDepth);
  EXPECT_EQ(CoverBy({300.0, DisparityAt(z - 0.399), 0.5, 0.3}), Cover::kSameDepth);
  EXPECT_EQ(CoverBy({300.0, DisparityAt(z - 0.401), 0.5, 0.3}), Cover::kInFront);
  EXPECT_EQ(CoverBy({300.0, DisparityAt(z + 0.399), 0.5, 0.3}), Cover::kSameDepth);
  // Behind the track it hides nothing.
  EXPECT_EQ(CoverBy({300.0, DisparityAt(z + 0.401), 0.5, 0.3}), Cover::kNone);
}

TEST(OcclusionTest, NoDisparityCoversNothing) {
  EXPECT_EQ(CoverBy({300.0, 0.0, 0.5, 0.3}), Cover::kNone);
  EXPECT_EQ(CoverOf({300.0, 20.0, 0.5, 0.3}, {300.0, 0.0, 0.5, 0.3}, kFocalPx, kBaselineM, 0.1),
            Cover::kNone);
}

// Frames of static obstacles in the optical frame, detected exactly.
class CoastingTest : public ::testing::Test {
 protected:
  static TrackerOptions Options() {
    TrackerOptions o;
    o.max_misses = 4;
    o.max_coasting_misses = 8;
    o.acceleration_std_mps2 = 0.1;
    return o;
  }
  // (x, z) [m] of the optical frame, width and depth [m].
  static Detection At(double x_m, double z_m, double width_m = 0.4, double depth_m = 0.3) {
    return {kFocalPx * x_m / z_m + 319.5, kFb / z_m, width_m, depth_m, 100};
  }
  FrameResult Frame(const std::vector<Detection>& detections) {
    const double t = frame_++ / 10.0;
    return tracker_.Step(t, {kFocalPx, kBaselineM, 319.5}, detections);
  }
  const TrackedObstacle* Track(std::uint64_t id) const {
    for (const auto& t : tracker_.tracks()) {
      if (t.id == id) return &t;
    }
    return nullptr;
  }
  Tracker tracker_{Options()};
  int frame_ = 0;
};

TEST_F(CoastingTest, AnOccludedTrackCoastsAndKeepsItsId) {
  const Detection bin = At(0.0, 4.0);
  for (int i = 0; i < 5; ++i) Frame({bin});
  ASSERT_NE(Track(1), nullptr);
  ASSERT_TRUE(Track(1)->confirmed);
  // A box nearer, in front of the bin: the bin is not seen.
  const Detection box = At(0.1, 2.5);
  for (int i = 0; i < 7; ++i) {
    const FrameResult r = Frame({box});
    ASSERT_NE(Track(1), nullptr) << "miss " << i + 1;
    EXPECT_TRUE(Track(1)->coasting);
    EXPECT_EQ(r.coasting, 1);
  }
  Frame({bin, box});
  ASSERT_NE(Track(1), nullptr);
  EXPECT_FALSE(Track(1)->coasting);
  EXPECT_EQ(Track(1)->consecutive_misses, 0);
}

TEST_F(CoastingTest, CoastingEndsAtItsMissLimit) {
  for (int i = 0; i < 5; ++i) Frame({At(0.0, 4.0)});
  const Detection box = At(0.1, 2.5);
  for (int i = 0; i < 7; ++i) Frame({box});
  ASSERT_NE(Track(1), nullptr);
  EXPECT_EQ(Track(1)->consecutive_misses, 7);
  Frame({box});  // the eighth
  EXPECT_EQ(Track(1), nullptr);
}

TEST_F(CoastingTest, AnUncoveredTrackIsDeletedAfterMaxMisses) {
  for (int i = 0; i < 5; ++i) Frame({At(0.0, 4.0)});
  // A box beside the bin, not in front of it.
  const Detection box = At(1.5, 2.5);
  for (int i = 0; i < 3; ++i) {
    Frame({box});
    ASSERT_NE(Track(1), nullptr);
    EXPECT_FALSE(Track(1)->coasting);
  }
  Frame({box});
  EXPECT_EQ(Track(1), nullptr);
}

TEST_F(CoastingTest, AMergedDetectionUpdatesNeitherTrackAndStartsNone) {
  const Detection left = At(-0.25, 3.0, 0.3);
  const Detection right = At(0.25, 3.0, 0.3);
  for (int i = 0; i < 5; ++i) Frame({left, right});
  ASSERT_EQ(tracker_.tracks().size(), 2u);
  const Detection merged = At(0.0, 3.0, 0.8);
  for (int i = 0; i < 6; ++i) {
    const FrameResult r = Frame({merged});
    EXPECT_EQ(r.merged_detections, 1);
    EXPECT_EQ(r.associated, 0);
    EXPECT_EQ(r.born, 0);
    EXPECT_EQ(r.coasting, 2);
  }
  const FrameResult apart = Frame({left, right});
  EXPECT_EQ(apart.associated, 2);
  EXPECT_EQ(apart.born, 0);
  ASSERT_NE(Track(1), nullptr);
  ASSERT_NE(Track(2), nullptr);
}

TEST_F(CoastingTest, ANewObstacleInFrontOfACoastingTrackIsBorn) {
  for (int i = 0; i < 5; ++i) Frame({At(0.0, 4.0)});
  const FrameResult r = Frame({At(0.0, 2.0)});
  EXPECT_EQ(r.born, 1);
  EXPECT_EQ(r.coasting, 1);
}

// Two obstacles merged into one group for 'frames' frames at 10 Hz, with
// the demo's acceleration noise; returns the tracker after it.
Tracker MergedFor(int frames, double coasting_acceleration_std_mps2) {
  TrackerOptions o;
  o.max_misses = 5;
  o.max_coasting_misses = 50;
  o.acceleration_std_mps2 = 1.0;
  o.coasting_acceleration_std_mps2 = coasting_acceleration_std_mps2;
  Tracker tracker(o);
  const auto at = [](double x_m, double width_m) {
    return Detection{kFocalPx * x_m / 3.0 + 319.5, kFb / 3.0, width_m, 0.3, 100};
  };
  int frame = 0;
  const geometry::StereoIntrinsics camera{kFocalPx, kBaselineM, 319.5};
  for (int i = 0; i < 20; ++i) tracker.Step(frame++ / 10.0, camera, {at(-0.3, 0.3), at(0.3, 0.3)});
  for (int i = 0; i < frames; ++i) tracker.Step(frame++ / 10.0, camera, {at(0.0, 0.9)});
  return tracker;
}

double PositionStd(const TrackedObstacle& t) { return std::sqrt(t.position_covariance_m2.trace()); }

TEST(MergedCoastingTest, TwoMergedTracksCoastForSecondsWithoutSpreadingOut) {
  const Tracker tracker = MergedFor(40, 0.1);
  ASSERT_EQ(tracker.tracks().size(), 2u);
  for (const TrackedObstacle& t : tracker.tracks()) {
    SCOPED_TRACE(t.id);
    EXPECT_TRUE(t.coasting);
    EXPECT_EQ(t.consecutive_misses, 40);
    EXPECT_NEAR(t.position_m.x(), 3.0, 0.1);
    EXPECT_NEAR(std::abs(t.position_m.y()), 0.3, 0.1);
    // Its velocity's spread when the merge began, over 4 s, dominates.
    EXPECT_LT(PositionStd(t), 1.5);
  }
}

TEST(MergedCoastingTest, CoastingSpreadFollowsItsOwnAcceleration) {
  // Over 3 s the spread grows with the coasting acceleration, not with
  // the one of a track that is seen.
  const Tracker slow = MergedFor(30, 0.1);
  const Tracker fast = MergedFor(30, 1.0);
  ASSERT_EQ(slow.tracks().size(), 2u);
  ASSERT_EQ(fast.tracks().size(), 2u);
  std::printf("position std after 3 s coasting: %.3f m (0.1 m/s^2), %.3f m (1 m/s^2)\n",
              PositionStd(slow.tracks()[0]), PositionStd(fast.tracks()[0]));
  EXPECT_LT(PositionStd(slow.tracks()[0]), 0.6 * PositionStd(fast.tracks()[0]));
  // Spread over metres, the tracks still coast: where they are is the
  // centre of the predicted state, not the mean of d = f B / Z over it.
  for (const TrackedObstacle& t : fast.tracks()) EXPECT_TRUE(t.coasting);
}

// How far one detection 'shift_px' to the side moves a static track at
// 4 m, with or without a nearer box covering part of its columns.
double LateralStepM(bool hidden, double shift_px) {
  TrackerOptions o;
  o.acceleration_std_mps2 = 0.1;
  Tracker tracker(o);
  const geometry::StereoIntrinsics camera{kFocalPx, kBaselineM, 319.5};
  const Detection bin{319.5, kFb / 4.0, 0.4, 0.3, 100};
  int frame = 0;
  for (int i = 0; i < 10; ++i) tracker.Step(frame++ / 10.0, camera, {bin});
  const double before = tracker.tracks().at(0).position_m.y();
  Detection seen = bin;
  seen.u_px += shift_px;
  // A box at 2.5 m whose edge reaches 15 px into the bin's 24 px half-width.
  const Detection box{319.5 - 15.0 - 0.5 * 0.5 * (kFb / 2.5) / kBaselineM, kFb / 2.5, 0.5, 0.3,
                      100};
  std::vector<Detection> detections{seen};
  if (hidden) detections.push_back(box);
  tracker.Step(frame++ / 10.0, camera, detections);
  for (const auto& t : tracker.tracks()) {
    if (t.id == 1) return std::abs(t.position_m.y() - before);
  }
  return -1.0;
}

TEST(HiddenDetectionTest, APartlyHiddenObstacleMovesItsTrackLessAcross) {
  const double open = LateralStepM(false, 3.0);
  const double hidden = LateralStepM(true, 3.0);
  std::printf("a 3 px column step moves the track %.4f m open, %.4f m partly hidden\n", open,
              hidden);
  ASSERT_GT(open, 0.0);
  ASSERT_GE(hidden, 0.0);
  EXPECT_LT(hidden, 0.3 * open);
}

TEST(CoastingOptionsTest, CoastingMayNotEndBeforeAPlainMiss) {
  TrackerOptions o;
  o.max_misses = 5;
  o.max_coasting_misses = 5;
  EXPECT_NO_THROW(CheckTrackerOptions(o));
  o.max_coasting_misses = 4;
  EXPECT_THROW(CheckTrackerOptions(o), std::invalid_argument);
}

TEST(CoastingOptionsTest, CoastingAccelerationMustBePositive) {
  TrackerOptions o;
  o.coasting_acceleration_std_mps2 = 1e-9;
  EXPECT_NO_THROW(CheckTrackerOptions(o));
  o.coasting_acceleration_std_mps2 = 0.0;
  EXPECT_THROW(CheckTrackerOptions(o), std::invalid_argument);
  o.coasting_acceleration_std_mps2 = std::nan("");
  EXPECT_THROW(CheckTrackerOptions(o), std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::tracking
