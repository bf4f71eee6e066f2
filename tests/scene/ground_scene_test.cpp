// Floors that are not flat and disparity that is not clean, through the
// shipped pipeline configuration: a stereo source the project's demo does
// not use (640x480, f = 525 px, B = 0.12 m, 0.6 m up, pitched 8 degrees
// down) with three boxes at 2.5-5.2 m, its floor calibrated from frames of
// the empty flat floor with the same noise. Each world runs in the
// calibrated mode and in the profile mode; the test prints both and asserts
// the profile mode's targets.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"
#include "services/common/geometry/angles.h"
#include "services/obstacle/xh/pipeline.h"
#include "services/obstacle/xh/xh_options.h"
#include "tests/scene/empty_floor_calibration.h"

namespace xhmap::xh {
namespace {

constexpr double kDeg = geometry::kRadPerDeg;
constexpr double kPitch = 8.0 * kDeg;
constexpr double kHeightM = 0.6;
constexpr int kFrames = 6;      // the profile's noise estimate settles over the first
constexpr int kJudged = 4;      // the last frames are judged
constexpr double kNearM = 0.3;  // cells this close to an obstacle or a transition are excused
constexpr int kGridCells = 80 * 80;

geometry::StereoIntrinsics Geometry() { return {525.0, 0.12, 319.5, 239.5}; }

// The disparity noise's seeds the noisy and ramp worlds run with (the
// first for the others); XHMAP_SCENE_SEED runs one other instead. A fit
// that holds on one seed can fail on another: 1, 7, 14 and 18 once did.
std::vector<std::uint64_t> Seeds() {
  if (const char* seed = std::getenv("XHMAP_SCENE_SEED")) return {std::strtoull(seed, nullptr, 10)};
  return {5, 1, 7, 14, 18};
}

scene::SceneOptions Camera(double sigma, double dropout, std::uint64_t seed = Seeds().front()) {
  scene::SceneOptions o;
  o.camera.focal_px = 525.0;
  o.camera.baseline_m = 0.12;
  o.camera.cx_px = 319.5;
  o.camera.cy_px = 239.5;
  o.camera.width = 640;
  o.camera.height = 480;
  o.mounting.height_m = kHeightM;
  o.mounting.pitch_rad = kPitch;
  o.noise.disparity_sigma_px = sigma;
  o.noise.dropout_fraction = dropout;
  o.noise.seed = seed;
  o.max_range_m = 20.0;
  return o;
}

std::vector<scene::Box> ThreeBoxes() {
  using scene::testing::MakeBox;
  return {MakeBox(2.5, 0.8, 0.4, 0.4, 0.6), MakeBox(3.8, -0.9, 0.5, 0.5, 0.8),
          MakeBox(5.2, 0.2, 0.6, 0.6, 1.0)};
}

// The floor calibrated like xhmap-calibrate does, from empty flat floor
// frames of the same noise.
FloorCalibration Calibrate(double sigma, double dropout, std::uint64_t seed = Seeds().front()) {
  return testing::CalibrateEmptyFloor(Camera(sigma, dropout, seed), Geometry(),
                                      geometry::RollPitch{0.0, kPitch});
}

PipelineOptions Shipped(const FloorCalibration& calibration, FloorMode mode) {
  PipelineOptions o = LoadPipelineOptions(std::string(XHMAP_SOURCE_DIR) + "/config/pipeline.yaml");
  o.camera_height_m = kHeightM;
  o.calibration = calibration;
  o.floor_mode = mode;
  return o;
}

using scene::testing::DistanceToFootprint;

struct Outcome {
  int false_cells = 0;        // most over the judged frames, of the floor alone
  int whole_false_cells = 0;  // the same on the whole frames
  int boxes_found = 0;        // fewest over the judged frames
  int boxes = 0;
};

// With 'count_false', occupied cells farther than kNearM from every
// obstacle and from every x in 'excused_x_m' (the ground's transitions);
// and the boxes whose footprint has an occupied cell within one cell.
Outcome Judge(const PipelineResult& r, const scene::Frame& frame,
              const std::vector<double>& excused_x_m, bool count_false) {
  Outcome o;
  o.boxes = static_cast<int>(frame.obstacles.size());
  std::vector<bool> found(frame.obstacles.size(), false);
  const OccupancyGrid& g = r.grid;
  for (int row = 0; row < g.height; ++row) {
    for (int col = 0; col < g.width; ++col) {
      if (g.At(col, row) < grid::kOccupancyObstacleMin) continue;
      const double x = g.origin_x_m + (col + 0.5) * g.resolution_m;
      const double y = g.origin_y_m + (row + 0.5) * g.resolution_m;
      double nearest = 1e9;
      for (std::size_t i = 0; i < frame.obstacles.size(); ++i) {
        const double e = DistanceToFootprint(frame.obstacles[i], x, y);
        nearest = std::min(nearest, e);
        if (e <= g.resolution_m) found[i] = true;
      }
      for (const double t : excused_x_m) nearest = std::min(nearest, std::abs(x - t));
      if (count_false && nearest > kNearM) ++o.false_cells;
    }
  }
  o.boxes_found = static_cast<int>(std::count(found.begin(), found.end(), true));
  return o;
}

struct World {
  std::string name;
  scene::SceneOptions scene;
  std::vector<double> excused_x_m;
  double calibration_sigma = 0.15;
  double calibration_dropout = 0.02;
  double imu_lag_s = 0.0;  // the IMU reports the roll of this much earlier
  int frames = kFrames;
  double frame_step_s = 0.1;
};

// False cells are counted on the frames with every obstacle pixel cleared
// (through the label image): an occupied cell there is floor taken for an
// obstacle. Disparity noise also spreads a box's own pixels over the
// neighbouring disparity bins, cells up to half a metre in front of a box
// at 5 m, which this does not count. Boxes are judged on the whole frames.
Outcome RunWorld(const World& w, FloorMode mode, bool floor_roll = true) {
  const FloorCalibration calibration =
      Calibrate(w.calibration_sigma, w.calibration_dropout, w.scene.noise.seed);
  PipelineOptions options = Shipped(calibration, mode);
  options.floor_roll.enabled = floor_roll;
  Pipeline pipeline(options);
  Pipeline floor_pipeline(options);
  const scene::Scene s(w.scene);
  Outcome worst;
  worst.boxes_found = 1 << 30;
  for (int i = 0; i < w.frames; ++i) {
    const double t = w.frame_step_s * i;
    const scene::Frame frame = s.Render(t);
    cv::Mat floor_only = frame.disparity.clone();
    floor_only.setTo(0.0f, frame.label >= scene::kLabelObstacleBase);
    const geometry::RollPitch tilt{s.RollAt(t - w.imu_lag_s), kPitch};
    const PipelineResult& f = floor_pipeline.Process(floor_only, Geometry(), tilt);
    const Outcome floor = Judge(f, frame, w.excused_x_m, /*count_false=*/true);
    const PipelineResult& r = pipeline.Process(frame.disparity, Geometry(), tilt);
    const Outcome all = Judge(r, frame, w.excused_x_m, /*count_false=*/true);
    if (i < std::min(kFrames - kJudged, w.frames / 4)) continue;
    worst.false_cells = std::max(worst.false_cells, floor.false_cells);
    worst.whole_false_cells = std::max(worst.whole_false_cells, all.false_cells);
    worst.boxes_found = std::min(worst.boxes_found, all.boxes_found);
    worst.boxes = all.boxes;
  }
  return worst;
}

void Print(const World& w, const Outcome& calibrated, const Outcome& profile) {
  std::printf(
      "world '%s': false cells of %d (floor alone / whole frame): calibrated %d / %d, profile %d / "
      "%d; boxes found %d/%d, %d/%d\n",
      w.name.c_str(), kGridCells, calibrated.false_cells, calibrated.whole_false_cells,
      profile.false_cells, profile.whole_false_cells, calibrated.boxes_found, calibrated.boxes,
      profile.boxes_found, profile.boxes);
}

World Noisy(double sigma, double dropout, std::uint64_t seed) {
  World w;
  char name[96];
  std::snprintf(name, sizeof(name), "flat, %.2f px, %.0f %% dropouts, seed %llu", sigma,
                100.0 * dropout, static_cast<unsigned long long>(seed));
  w.name = name;
  w.scene = Camera(sigma, dropout, seed);
  w.scene.boxes = ThreeBoxes();
  return w;
}

TEST(GroundSceneTest, NoisyFlatFloor) {
  // The floor calibrated once, at 0.15 px and 2 % dropouts, then seen with
  // more noise (a darker room, a worse matcher): 0.5 px with 10 % dropouts
  // gives no false cell; 1.0 px with 20 % at most 0.5 % of the grid.
  const struct {
    double sigma, dropout;
    int most_false;
  } cases[] = {{0.15, 0.02, 0}, {0.5, 0.10, 0}, {1.0, 0.20, kGridCells / 200}};
  for (const std::uint64_t seed : Seeds()) {
    for (const auto& c : cases) {
      const World w = Noisy(c.sigma, c.dropout, seed);
      const Outcome calibrated = RunWorld(w, FloorMode::kCalibrated);
      const Outcome profile = RunWorld(w, FloorMode::kProfile);
      Print(w, calibrated, profile);
      EXPECT_LE(profile.false_cells, c.most_false) << w.name;
      EXPECT_LE(profile.whole_false_cells, c.most_false) << w.name;
      EXPECT_EQ(profile.boxes_found, profile.boxes) << w.name;
    }
  }
}

TEST(GroundSceneTest, RollTheImuGetsWrongAndASlopeAcross) {
  // Roll oscillating with the IMU late (+-5 deg at 2 Hz, 50 ms: 0 false
  // cells; +-10 deg at 1 Hz, 100 ms: at most 0.5 %), and a floor sloping 3
  // degrees across the view with the IMU level: the floor's own roll
  // corrects both.
  const struct {
    const char* name;
    double amplitude_deg, frequency_hz, lag_s, cross_deg;
    int most_false;
  } cases[] = {{"roll +-5 deg 2 Hz, IMU 50 ms late", 5.0, 2.0, 0.05, 0.0, 0},
               {"roll +-10 deg 1 Hz, IMU 100 ms late", 10.0, 1.0, 0.1, 0.0, kGridCells / 200},
               {"floor sloping 3 deg across", 0.0, 0.0, 0.0, 3.0, 0}};
  for (const auto& c : cases) {
    World w;
    w.name = c.name;
    w.scene = Camera(0.15, 0.02);
    w.scene.boxes = ThreeBoxes();
    w.scene.roll_motion.amplitude_rad = c.amplitude_deg * kDeg;
    w.scene.roll_motion.frequency_hz = c.frequency_hz;
    w.scene.ground.cross_slope_rad = c.cross_deg * kDeg;
    w.imu_lag_s = c.lag_s;
    w.frames = 25;  // over a whole period at 1 Hz
    w.frame_step_s = 0.04;
    const Outcome calibrated = RunWorld(w, FloorMode::kCalibrated);
    const Outcome profile = RunWorld(w, FloorMode::kProfile);
    const Outcome imu_only = RunWorld(w, FloorMode::kProfile, /*floor_roll=*/false);
    Print(w, calibrated, profile);
    std::printf("  profile mode with the IMU's roll alone: %d / %d false cells\n",
                imu_only.false_cells, imu_only.whole_false_cells);
    EXPECT_LE(profile.false_cells, c.most_false) << w.name;
    EXPECT_LE(profile.whole_false_cells, c.most_false) << w.name;
    EXPECT_GT(imu_only.false_cells, 10 * c.most_false + 10) << w.name << ": the roll must matter";
    EXPECT_EQ(profile.boxes_found, profile.boxes) << w.name;
  }
}

// A ramp of 'degrees' (down when negative) from 'start_m', boxes beside
// it on the flat part and one standing on the ramp.
World Ramp(double degrees, double start_m, std::uint64_t seed) {
  World w;
  char name[96];
  std::snprintf(name, sizeof(name), "%+.0f deg ramp from %.1f m, seed %llu", degrees, start_m,
                static_cast<unsigned long long>(seed));
  w.name = name;
  w.scene = Camera(0.15, 0.02, seed);
  w.scene.ground.segments = {{start_m, degrees * kDeg, 0.0}};
  using scene::testing::MakeBox;
  w.scene.boxes = {MakeBox(2.0, 0.9, 0.4, 0.4, 0.6), MakeBox(start_m + 1.5, -0.4, 0.5, 0.5, 0.6)};
  w.excused_x_m = {start_m};
  return w;
}

TEST(GroundSceneTest, RampsAreFloor) {
  for (const std::uint64_t seed : Seeds()) {
    for (const double degrees : {3.0, 5.0, 10.0, -3.0, -5.0, -10.0}) {
      for (const double start : {2.0, 3.0, 4.0}) {
        const World w = Ramp(degrees, start, seed);
        const Outcome calibrated = RunWorld(w, FloorMode::kCalibrated);
        const Outcome profile = RunWorld(w, FloorMode::kProfile);
        Print(w, calibrated, profile);
        EXPECT_EQ(profile.false_cells, 0) << w.name;
        EXPECT_EQ(profile.boxes_found, profile.boxes) << w.name;  // also the one on the ramp
      }
    }
  }
}

// Occupied cells of the floor alone within 'within_m' beyond x, across the
// view (|y| < 1 m), on the last frame.
int OccupiedBeyond(const World& w, FloorMode mode, double x, double within_m,
                   double slope_limit_deg = 10.0) {
  const FloorCalibration calibration = Calibrate(w.calibration_sigma, w.calibration_dropout);
  PipelineOptions options = Shipped(calibration, mode);
  options.profile.slope_limit_rad = slope_limit_deg * kDeg;
  Pipeline pipeline(options);
  const scene::Scene s(w.scene);
  int occupied = 0;
  for (int i = 0; i < kFrames; ++i) {
    const scene::Frame frame = s.Render(0.1 * i);
    cv::Mat floor_only = frame.disparity.clone();
    floor_only.setTo(0.0f, frame.label >= scene::kLabelObstacleBase);
    const PipelineResult& r =
        pipeline.Process(floor_only, Geometry(), geometry::RollPitch{0.0, kPitch});
    if (i + 1 < kFrames) continue;
    const OccupancyGrid& g = r.grid;
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        const double cx = g.origin_x_m + (col + 0.5) * g.resolution_m;
        const double cy = g.origin_y_m + (row + 0.5) * g.resolution_m;
        if (cx >= x && cx <= x + within_m && std::abs(cy) < 1.0 &&
            g.At(col, row) >= grid::kOccupancyObstacleMin) {
          ++occupied;
        }
      }
    }
  }
  return occupied;
}

TEST(GroundSceneTest, SteepSlopesAndKerbsAreObstacles) {
  // A 15 degree slope from 3 m rises 0.27 m a metre: an obstacle within a
  // metre of its foot. So is a 0.12 m kerb across the view at 3 m.
  World steep;
  steep.name = "15 deg slope from 3 m";
  steep.scene = Camera(0.15, 0.02);
  steep.scene.ground.segments = {{3.0, 15.0 * kDeg, 0.0}};
  World kerb;
  kerb.name = "0.12 m kerb at 3 m";
  kerb.scene = Camera(0.15, 0.02);
  kerb.scene.ground.segments = {{3.0, 0.0, 0.12}};
  for (const World* w : {&steep, &kerb}) {
    const int calibrated = OccupiedBeyond(*w, FloorMode::kCalibrated, 2.9, 1.0);
    const int profile = OccupiedBeyond(*w, FloorMode::kProfile, 2.9, 1.0);
    std::printf(
        "world '%s': occupied cells within 1 m beyond the foot: calibrated %d, profile %d\n",
        w->name.c_str(), calibrated, profile);
    // Across the 2 m the grid sees there (|y| < 1 m), at least half the
    // cells of one row.
    EXPECT_GE(profile, 10) << w->name;
  }
  // The limit, inside and outside: with a limit of 16 degrees the same
  // slope is floor; with 12 it is an obstacle within 2 m of its foot (the
  // band's noise tolerance lets a slope 1-2 degrees past the limit pass as
  // floor for a metre or two).
  EXPECT_EQ(OccupiedBeyond(steep, FloorMode::kProfile, 2.9, 2.0, 16.0), 0);
  EXPECT_GE(OccupiedBeyond(steep, FloorMode::kProfile, 2.9, 2.0, 12.0), 20);
}

TEST(GroundSceneTest, NothingIsFreeBeyondADropOff) {
  World w;
  w.name = "floor ending at 6 m";
  w.scene = Camera(0.15, 0.02);
  w.scene.ground.end_x_m = 6.0;
  w.scene.boxes = ThreeBoxes();
  for (const FloorMode mode : {FloorMode::kCalibrated, FloorMode::kProfile}) {
    Pipeline pipeline(Shipped(Calibrate(0.15, 0.02), mode));
    const scene::Scene s(w.scene);
    const PipelineResult* r = nullptr;
    for (int i = 0; i < kFrames; ++i) {
      r = &pipeline.Process(s.Render(0.1 * i).disparity, Geometry(),
                            geometry::RollPitch{0.0, kPitch});
    }
    int free_beyond = 0, free_before = 0;
    const OccupancyGrid& g = r->grid;
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        const double x = g.origin_x_m + (col + 0.5) * g.resolution_m;
        if (g.At(col, row) != grid::kOccupancyFree) continue;
        (x > 6.0 + g.resolution_m ? free_beyond : free_before) += 1;
      }
    }
    std::printf("world '%s', %s mode: free cells before the edge %d, beyond %d\n", w.name.c_str(),
                mode == FloorMode::kProfile ? "profile" : "calibrated", free_before, free_beyond);
    EXPECT_EQ(free_beyond, 0);
    EXPECT_GT(free_before, 500);  // the floor before the edge is free
  }
}

}  // namespace
}  // namespace xhmap::xh
