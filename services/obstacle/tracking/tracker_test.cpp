#include "services/obstacle/tracking/tracker.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "services/common/testing/allocation_counter.h"

namespace xhmap::tracking {
namespace {

constexpr double kPrecision = 1e-12;
constexpr double kDt = 1.0 / 15.0;

geometry::StereoIntrinsics TestCamera() { return {486.0, 0.12, 319.5}; }

// An obstacle moving at constant velocity in the optical frame.
struct Truth {
  double x_m, z_m, vx_mps, vz_mps;
  Truth At(double t) const { return {x_m + vx_mps * t, z_m + vz_mps * t, vx_mps, vz_mps}; }
  Eigen::Vector2d Base() const { return {z_m, -x_m}; }
};

Detection Exact(const Truth& t, double width = 0.5, double depth = 0.3) {
  const auto c = TestCamera();
  return {c.focal_px * t.x_m / t.z_m + c.cx_px, c.focal_px * c.baseline_m / t.z_m, width, depth,
          100};
}

Eigen::Vector2d Triangulated(const Detection& d) {
  const auto c = TestCamera();
  const double z = c.focal_px * c.baseline_m / d.d_px;
  return {z, -(d.u_px - c.cx_px) * z / c.focal_px};
}

TrackerOptions SimulationOptions() {
  TrackerOptions o;
  o.disparity_std_px = 0.3;
  o.column_std_px = 1.5;
  // The simulated obstacles move at constant velocity.
  o.acceleration_std_mps2 = 0.05;
  return o;
}

// Three obstacles that stay at least a metre apart, detected with noise,
// 10% misses and on average one clutter detection per frame.
TEST(TrackerTest, FollowsSeparatedObstaclesWithoutIdSwitches) {
  const std::vector<Truth> objects = {
      {-1.5, 3.0, 0.05, 0.1}, {0.0, 6.0, 0.0, -0.2}, {1.5, 4.0, 0.05, -0.1}};
  constexpr int kFrames = 300;
  constexpr int kWarmUp = 30;  // 2 s to converge
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::poisson_distribution<int> clutter_count(1.0);
  Tracker tracker(SimulationOptions());

  std::vector<std::set<std::uint64_t>> ids(objects.size());
  std::vector<int> matched(objects.size(), 0);
  double track_sq = 0.0;
  int track_n = 0;
  double raw_sq = 0.0;
  int raw_n = 0;
  for (int k = 0; k < kFrames; ++k) {
    const double t = k * kDt;
    std::vector<Detection> detections;
    std::vector<int> source;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (uniform(rng) < 0.1) continue;
      Detection d = Exact(objects[i].At(t));
      d.d_px += 0.3 * normal(rng);
      d.u_px += 1.5 * normal(rng);
      detections.push_back(d);
      source.push_back(static_cast<int>(i));
    }
    for (int c = clutter_count(rng); c > 0; --c) {
      detections.push_back({640.0 * uniform(rng), 8.0 + 32.0 * uniform(rng), 0.2, 0.2, 20});
      source.push_back(-1);
    }
    const FrameResult r = tracker.Step(t, TestCamera(), detections);
    ASSERT_EQ(r.status, FrameStatus::kOk);
    EXPECT_EQ(r.filter_failures, 0);
    if (k < kWarmUp) continue;
    for (std::size_t j = 0; j < detections.size(); ++j) {
      if (source[j] < 0) continue;
      raw_sq += (Triangulated(detections[j]) - objects[source[j]].At(t).Base()).squaredNorm();
      ++raw_n;
    }
    std::set<std::uint64_t> taken;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const Eigen::Vector2d truth = objects[i].At(t).Base();
      const TrackedObstacle* best = nullptr;
      for (const auto& track : tracker.tracks()) {
        if (!track.confirmed) continue;
        if ((track.position_m - truth).norm() > 1.0) continue;
        if (!best || (track.position_m - truth).norm() < (best->position_m - truth).norm()) {
          best = &track;
        }
      }
      if (!best) continue;
      EXPECT_TRUE(taken.insert(best->id).second) << "one track near two obstacles";
      ids[i].insert(best->id);
      ++matched[i];
      track_sq += (best->position_m - truth).squaredNorm();
      ++track_n;
    }
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    EXPECT_EQ(ids[i].size(), 1u) << "obstacle " << i << " changed id";
    EXPECT_GE(matched[i], (kFrames - kWarmUp) * 95 / 100) << "obstacle " << i;
  }
  const double track_rmse = std::sqrt(track_sq / track_n);
  const double raw_rmse = std::sqrt(raw_sq / raw_n);
  std::printf("position RMSE: tracks %.4f m, raw detections %.4f m (ratio %.2f)\n", track_rmse,
              raw_rmse, raw_rmse / track_rmse);
  EXPECT_LT(3.0 * track_rmse, raw_rmse) << "track " << track_rmse << " m, raw " << raw_rmse << " m";
  int confirmed = 0;
  for (const auto& track : tracker.tracks()) confirmed += track.confirmed ? 1 : 0;
  EXPECT_EQ(confirmed, 3);
  // Each confirmed track estimates the velocity of its obstacle, in
  // base_link (vx = vZ, vy = -vX).
  const double t_end = (kFrames - 1) * kDt;
  for (const auto& track : tracker.tracks()) {
    if (!track.confirmed) continue;
    const Truth* nearest = &objects[0];
    for (const auto& o : objects) {
      if ((o.At(t_end).Base() - track.position_m).norm() <
          (nearest->At(t_end).Base() - track.position_m).norm()) {
        nearest = &o;
      }
    }
    EXPECT_NEAR(track.velocity_mps.x(), nearest->vz_mps, 0.1) << "track " << track.id;
    EXPECT_NEAR(track.velocity_mps.y(), -nearest->vx_mps, 0.1) << "track " << track.id;
  }
}

class RulesTest : public ::testing::Test {
 protected:
  RulesTest() {
    options_.confirm_hits = 3;
    options_.confirm_window = 5;
    options_.max_misses = 4;
  }
  // One frame: the obstacle when 'seen', nothing otherwise.
  FrameResult Frame(bool seen) {
    const double t = frame_ * kDt;
    ++frame_;
    std::vector<Detection> d;
    if (seen) d.push_back(Exact(object_.At(t)));
    return tracker_.Step(t, TestCamera(), d);
  }
  TrackerOptions options_;
  Tracker tracker_{[] {
    TrackerOptions o;
    o.confirm_hits = 3;
    o.confirm_window = 5;
    o.max_misses = 4;
    return o;
  }()};
  Truth object_{0.5, 3.0, 0.1, -0.2};
  int frame_ = 0;
};

TEST_F(RulesTest, ConfirmedAfterMHits) {
  EXPECT_EQ(Frame(true).born, 1);
  ASSERT_EQ(tracker_.tracks().size(), 1u);
  EXPECT_FALSE(tracker_.tracks()[0].confirmed);
  EXPECT_EQ(Frame(true).associated, 1);
  EXPECT_FALSE(tracker_.tracks()[0].confirmed);
  Frame(true);
  ASSERT_EQ(tracker_.tracks().size(), 1u);
  EXPECT_TRUE(tracker_.tracks()[0].confirmed);
  EXPECT_EQ(tracker_.tracks()[0].id, 1u);
  EXPECT_EQ(tracker_.tracks()[0].detection_count, 3);
  EXPECT_NEAR(tracker_.tracks()[0].age_s, 2 * kDt, kPrecision);
}

TEST_F(RulesTest, ConfirmedWithAMissInsideTheWindow) {
  Frame(true);
  Frame(true);
  Frame(false);
  EXPECT_FALSE(tracker_.tracks()[0].confirmed);
  EXPECT_EQ(tracker_.tracks()[0].consecutive_misses, 1);
  Frame(true);
  ASSERT_EQ(tracker_.tracks().size(), 1u);
  EXPECT_TRUE(tracker_.tracks()[0].confirmed);
  EXPECT_EQ(tracker_.tracks()[0].consecutive_misses, 0);
}

TEST_F(RulesTest, TentativeTrackDeletedWhenWindowEndsUnconfirmed) {
  Frame(true);
  Frame(false);
  Frame(false);
  Frame(true);
  ASSERT_EQ(tracker_.tracks().size(), 1u);
  // Frame 5 closes the window with 2 hits of 3.
  EXPECT_EQ(Frame(false).deleted, 1);
  EXPECT_TRUE(tracker_.tracks().empty());
}

TEST_F(RulesTest, ConfirmedTrackDeletedAfterKMisses) {
  for (int i = 0; i < 6; ++i) Frame(true);
  ASSERT_TRUE(tracker_.tracks()[0].confirmed);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(Frame(false).deleted, 0);
    ASSERT_EQ(tracker_.tracks().size(), 1u);
    EXPECT_EQ(tracker_.tracks()[0].consecutive_misses, i + 1);
  }
  EXPECT_EQ(Frame(false).deleted, 1);
  EXPECT_TRUE(tracker_.tracks().empty());
}

TEST_F(RulesTest, IdsAreNeverReused) {
  for (int i = 0; i < 4; ++i) Frame(true);
  ASSERT_EQ(tracker_.tracks()[0].id, 1u);
  for (int i = 0; i < 4; ++i) Frame(false);
  ASSERT_TRUE(tracker_.tracks().empty());
  Frame(true);
  ASSERT_EQ(tracker_.tracks().size(), 1u);
  EXPECT_EQ(tracker_.tracks()[0].id, 2u);
}

TEST(TrackerTest, BirthStateInBaseLink) {
  TrackerOptions o;
  o.confirm_hits = 1;
  Tracker tracker(o);
  // X = 0.5 m right of the axis, Z = 3 m ahead: base_link (3, -0.5).
  const Truth truth{0.5, 3.0, 0.0, 0.0};
  const Detection d = Exact(truth, 0.6, 0.4);
  tracker.Step(0.0, TestCamera(), {d});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const TrackedObstacle& t = tracker.tracks()[0];
  EXPECT_TRUE(t.confirmed);
  EXPECT_NEAR(t.position_m.x(), 3.0, 1e-9);
  EXPECT_NEAR(t.position_m.y(), -0.5, 1e-9);
  EXPECT_NEAR(t.width_m, 0.6, kPrecision);
  EXPECT_NEAR(t.depth_m, 0.4, kPrecision);
  EXPECT_EQ(t.detection_count, 1);
  EXPECT_NEAR(t.age_s, 0.0, kPrecision);
  // Covariance J R J^T in (Z, X), then x = Z, y = -X flips the cross term.
  ukf::StereoPoint p;
  const Eigen::Matrix2d R = Eigen::Vector2d(0.25, 4.0).asDiagonal();
  ASSERT_TRUE(ukf::Triangulate(TestCamera(), {d.d_px, d.u_px}, R, &p));
  EXPECT_NEAR(t.position_covariance_m2(0, 0), p.covariance(0, 0), 1e-12);
  EXPECT_NEAR(t.position_covariance_m2(1, 1), p.covariance(1, 1), 1e-12);
  EXPECT_NEAR(t.position_covariance_m2(0, 1), -p.covariance(0, 1), 1e-12);
  EXPECT_GT(p.covariance(0, 1), 0.0);
  EXPECT_NEAR(t.velocity_covariance_m2ps2(0, 0), 1.0, kPrecision);
  EXPECT_NEAR(t.velocity_covariance_m2ps2(0, 1), 0.0, kPrecision);
}

TEST(TrackerTest, SizeIsSmoothed) {
  TrackerOptions o;
  o.size_smoothing = 0.5;
  Tracker tracker(o);
  const Truth truth{0.0, 3.0, 0.0, 0.0};
  tracker.Step(0.0, TestCamera(), {Exact(truth, 1.0, 1.0)});
  tracker.Step(kDt, TestCamera(), {Exact(truth, 2.0, 0.0)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_NEAR(tracker.tracks()[0].width_m, 1.5, kPrecision);
  EXPECT_NEAR(tracker.tracks()[0].depth_m, 0.5, kPrecision);
}

// A static obstacle 3 m ahead, seen in frames 0..4 with 100 px (Exact), so
// that the tracker holds one confirmed track of 100 px; and a detection of
// it with 'pixels' px.
const Truth kStatic{0.0, 3.0, 0.0, 0.0};
void ConfirmTheStaticTrack(Tracker& tracker) {
  for (int k = 0; k < 5; ++k) tracker.Step(k * kDt, TestCamera(), {Exact(kStatic)});
}
Detection StaticDetection(int pixels) {
  Detection d = Exact(kStatic);
  d.pixel_count = pixels;
  return d;
}

// One of fewer than min_pixel_fraction (0.25) of the track's 100 px at the
// same place is refused and starts no track, one of exactly that many is
// taken.
TEST(TrackerTest, ASliverOfATrackDoesNotMoveIt) {
  for (const int sliver_px : {24, 25}) {
    SCOPED_TRACE(sliver_px);
    Tracker tracker;
    ConfirmTheStaticTrack(tracker);
    ASSERT_EQ(tracker.tracks().size(), 1u);
    ASSERT_TRUE(tracker.tracks()[0].confirmed);
    const FrameResult r = tracker.Step(5 * kDt, TestCamera(), {StaticDetection(sliver_px)});
    ASSERT_EQ(tracker.tracks().size(), 1u);
    const bool taken = sliver_px >= 25;
    EXPECT_EQ(r.associated, taken ? 1 : 0);
    EXPECT_EQ(r.unassigned_in_gate, taken ? 0 : 1);
    EXPECT_EQ(r.born, 0);
    EXPECT_EQ(tracker.tracks()[0].consecutive_misses, taken ? 0 : 1);
  }
}

// The track's pixel count follows its detections with size_smoothing: after
// detections of 100 px and then 40 px (0.5: 70 px), 17 px is refused and
// 18 px (0.25 x 70 = 17.5) taken.
TEST(TrackerTest, ThePixelCountIsSmoothed) {
  for (const int next_px : {17, 18}) {
    SCOPED_TRACE(next_px);
    TrackerOptions o;
    o.size_smoothing = 0.5;
    Tracker tracker(o);
    ConfirmTheStaticTrack(tracker);
    ASSERT_EQ(tracker.Step(5 * kDt, TestCamera(), {StaticDetection(40)}).associated, 1);
    EXPECT_EQ(tracker.Step(6 * kDt, TestCamera(), {StaticDetection(next_px)}).associated,
              next_px >= 18 ? 1 : 0);
  }
}

// min_pixel_fraction 0 takes a detection of any size.
TEST(TrackerTest, WithoutThePixelRuleAnySizeIsTaken) {
  TrackerOptions o;
  o.min_pixel_fraction = 0.0;
  Tracker tracker(o);
  ConfirmTheStaticTrack(tracker);
  EXPECT_EQ(tracker.Step(5 * kDt, TestCamera(), {StaticDetection(0)}).associated, 1);
}

TEST(TrackerTest, BadDetectionsAreRejected) {
  Tracker tracker;
  const std::vector<Detection> bad = {{NAN, 10.0, 0.5, 0.5, 10},   {300.0, INFINITY, 0.5, 0.5, 10},
                                      {300.0, 0.0, 0.5, 0.5, 10},  {300.0, -4.0, 0.5, 0.5, 10},
                                      {300.0, 10.0, NAN, 0.5, 10}, {300.0, 10.0, 0.5, -1.0, 10}};
  const FrameResult r = tracker.Step(0.0, TestCamera(), bad);
  EXPECT_EQ(r.status, FrameStatus::kOk);
  EXPECT_EQ(r.rejected_detections, 6);
  EXPECT_EQ(r.born, 0);
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(TrackerTest, BadFramesChangeNothing) {
  Tracker tracker;
  const Truth truth{0.0, 3.0, 0.0, 0.0};
  ASSERT_EQ(tracker.Step(1.0, TestCamera(), {Exact(truth)}).status, FrameStatus::kOk);
  const TrackedObstacle before = tracker.tracks().at(0);
  EXPECT_EQ(tracker.Step(NAN, TestCamera(), {Exact(truth)}).status, FrameStatus::kInvalidTime);
  EXPECT_EQ(tracker.Step(0.5, TestCamera(), {Exact(truth)}).status, FrameStatus::kTimeWentBack);
  EXPECT_EQ(tracker.Step(2.0, {0.0, 0.12, 319.5}, {Exact(truth)}).status,
            FrameStatus::kInvalidCamera);
  EXPECT_EQ(tracker.Step(2.0, {486.0, NAN, 319.5}, {Exact(truth)}).status,
            FrameStatus::kInvalidCamera);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].position_m, before.position_m);
  EXPECT_EQ(tracker.tracks()[0].detection_count, before.detection_count);
  EXPECT_STREQ(ToString(FrameStatus::kTimeWentBack), "time before the previous frame");
}

// A tracker that starts again after a step back of more than 1 s, fed one
// static obstacle 3 m ahead.
class TrackerTimeJumpTest : public ::testing::Test {
 protected:
  static TrackerOptions Options() {
    TrackerOptions o;
    o.reset_after_time_jump_s = 1.0;
    return o;
  }

  FrameResult StepAt(double time_s) {
    return tracker_.Step(time_s, TestCamera(), {Exact({0.0, 3.0, 0.0, 0.0})});
  }

  Tracker tracker_{Options()};
};

TEST_F(TrackerTimeJumpTest, AStepBackUpToTheResetThresholdIsRefused) {
  ASSERT_EQ(StepAt(10.0).status, FrameStatus::kOk);
  const FrameResult r = StepAt(9.0);
  EXPECT_EQ(r.status, FrameStatus::kTimeWentBack);
  EXPECT_FALSE(r.reset);
  EXPECT_EQ(tracker_.tracks().size(), 1u);
}

TEST_F(TrackerTimeJumpTest, AJumpBackBeyondTheThresholdStartsTrackingAgain) {
  // A frame stamped far in the future, then the real clock again: tracking
  // must not freeze for good.
  ASSERT_EQ(StepAt(2147483647.0).status, FrameStatus::kOk);
  ASSERT_EQ(tracker_.tracks().size(), 1u);
  const std::uint64_t old_id = tracker_.tracks()[0].id;
  const FrameResult r = StepAt(100.0);
  EXPECT_EQ(r.status, FrameStatus::kOk);
  EXPECT_TRUE(r.reset);
  ASSERT_EQ(tracker_.tracks().size(), 1u);  // born again from this frame
  EXPECT_GT(tracker_.tracks()[0].id, old_id);
  EXPECT_EQ(StepAt(100.1).status, FrameStatus::kOk);
  // Just past the threshold.
  EXPECT_TRUE(StepAt(100.1 - 1.001).reset);
}

TEST(TrackerTest, CapacityLimitsBirths) {
  TrackerOptions o;
  o.max_tracks = 2;
  Tracker tracker(o);
  std::vector<Detection> d;
  for (int i = 0; i < 4; ++i) d.push_back(Exact({-1.5 + i, 3.0, 0.0, 0.0}));
  const FrameResult r = tracker.Step(0.0, TestCamera(), d);
  EXPECT_EQ(r.born, 2);
  EXPECT_EQ(r.dropped_detections, 2);
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

TEST(TrackerTest, OptionsAreChecked) {
  TrackerOptions o;
  o.confirm_hits = 6;
  EXPECT_THROW(Tracker{o}, std::invalid_argument);
  o = {};
  o.confirm_window = 33;
  EXPECT_THROW(Tracker{o}, std::invalid_argument);
  o = {};
  o.gate_chi2 = 0.0;
  EXPECT_THROW(Tracker{o}, std::invalid_argument);
  o = {};
  o.size_smoothing = 1.5;
  try {
    Tracker t(o);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tracker option size_smoothing: must be in (0, 1]");
  }
  for (const double fraction : {0.0, 0.9}) {
    o = {};
    o.min_pixel_fraction = fraction;
    EXPECT_NO_THROW(Tracker{o});
  }
  for (const double fraction : {-0.01, 0.91, static_cast<double>(NAN)}) {
    o = {};
    o.min_pixel_fraction = fraction;
    EXPECT_THROW(Tracker{o}, std::invalid_argument);
  }
}

TEST(TrackerTest, NoAllocationAfterWarmUp) {
  // Twenty obstacles side by side hold each other's columns: their tracks
  // coast and are born again, and how many live at the end depends on every
  // rule. Without the pixel rule 20 do (with it 17), which is what this test
  // needs: full arrays.
  TrackerOptions options = SimulationOptions();
  options.min_pixel_fraction = 0.0;
  Tracker tracker(options);
  std::vector<Truth> objects;
  for (int i = 0; i < 20; ++i) objects.push_back({-3.0 + 0.3 * i, 3.0 + 0.2 * i, 0.05, -0.05});
  std::vector<Detection> detections;
  detections.reserve(64);
  const auto frame = [&](int k) {
    detections.clear();
    for (const auto& o : objects) detections.push_back(Exact(o.At(k * kDt)));
    // One clutter detection that comes and goes.
    if (k % 3 == 0) detections.push_back({20.0 + k, 30.0, 0.1, 0.1, 5});
    return tracker.Step(k * kDt, TestCamera(), detections);
  };
  for (int k = 0; k < 20; ++k) frame(k);
  long allocations = 0;
  {
    const xhmap::testing::CountAllocations counter;
    for (int k = 20; k < 60; ++k) frame(k);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(tracker.tracks().size(), 20u);
}

}  // namespace
}  // namespace xhmap::tracking
