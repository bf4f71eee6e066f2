// The paper preset end to end without DDS: config/paper/obstacle.yaml and
// the pipeline file it names, through the service's option loaders (the
// whole file is checked in tests/config), run on
// 3 s of the demo scene (config/scenes/demo.yaml, exact disparity).

#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_options.h"
#include "services/common/config/dictionary.h"
#include "services/common/grid/cell_values.h"
#include "services/common/pictures/disc_map.h"
#include "services/common/pictures/drawing.h"
#include "services/obstacle/frame_processor.h"
#include "services/obstacle/obstacle_options.h"

namespace xhmap {
namespace {

constexpr double kRateHz = 10.0;
constexpr int kFrames = 30;
// [m] how far from an obstacle's front face its marks may lie.
constexpr double kNearM = 0.4;

obstacle::ObstacleServiceOptions PaperOptions() {
  const std::string dir = std::string(XHMAP_SOURCE_DIR) + "/config/paper";
  const auto config = config::Dictionary::LoadFile(dir + "/obstacle.yaml");
  return obstacle::CreateObstacleServiceOptions(config.GetDictionary("obstacle"), dir);
}

// Front face centre of a ground-truth obstacle, in base_link and, half way
// up, in the left camera's optical frame.
struct Front {
  Eigen::Vector2d base;     // (x, y) on the floor
  Eigen::Vector3d optical;  // (X, Y, Z)
};

Front FrontOf(const scene::GroundTruthObstacle& o, const geometry::CameraMounting& mounting) {
  const Eigen::Vector3d point(o.center_m.x() - 0.5 * o.footprint_m.x(), o.center_m.y(),
                              0.5 * o.height_m);
  const Eigen::Matrix3d to_base = geometry::OpticalToBaseRotation(mounting);
  return {point.head<2>(), to_base.transpose() * (point - scene::LeftCameraCentre(mounting))};
}

bool GridMarksNear(const grid::OccupancyGrid& g, const Eigen::Vector2d& p) {
  for (double dx = -kNearM; dx <= kNearM; dx += g.resolution_m) {
    for (double dy = -kNearM; dy <= kNearM; dy += g.resolution_m) {
      int col = 0;
      int row = 0;
      if (g.CellOf(p.x() + dx, p.y() + dy, col, row) &&
          g.At(col, row) == grid::kOccupancyObstacle) {
        return true;
      }
    }
  }
  return false;
}

int DiscPixelsNear(const cv::Mat& image, const pictures::DiscMapOptions& o, double x_m,
                   double z_m) {
  const cv::Point2d c = pictures::DiscMapPoint(o, x_m, z_m);
  const int r = static_cast<int>(kNearM / o.resolution_m);
  const cv::Rect window =
      cv::Rect(static_cast<int>(c.x) - r, static_cast<int>(c.y) - r, 2 * r, 2 * r) &
      cv::Rect(0, 0, image.cols, image.rows);
  return cv::countNonZero(image(window) == pictures::kDiscMapDisc);
}

TEST(PaperPresetTest, LoadsThePapersChoices) {
  const obstacle::ObstacleServiceOptions o = PaperOptions();
  EXPECT_FALSE(o.pipeline.height_band.metric_enabled);
  EXPECT_NEAR(o.pipeline.height_band.top_fraction, 1.0 / 3.0, 1e-3);
  EXPECT_EQ(o.pipeline.xh_map.band_count, 20);
  const grid::XhMapLayout layout(o.pipeline.xh_map, 640);
  EXPECT_EQ(layout.bins(), 21);  // the paper's levels 4..24
  // Z = f B / d on the demo camera: level 24 at 1 m, level 4 at 5.3 m.
  EXPECT_NEAR(58.32 / layout.BinCentre(layout.bins() - 1), 1.0, 0.01);
  EXPECT_NEAR(58.32 / layout.BinCentre(0), 5.3, 0.01);
  EXPECT_EQ(o.pipeline.floor_mode, xh::FloorMode::kCalibrated);
  EXPECT_TRUE(o.pipeline.pitch_compensation);
  EXPECT_EQ(o.tracking.motion_model, tracking::MotionModel::kConstantPosition);
  EXPECT_TRUE(o.publish_disc_map);
}

TEST(PaperPresetTest, DemoSceneGivesGridDiscsAndStaticTracks) {
  const obstacle::ObstacleServiceOptions options = PaperOptions();
  const scene::SceneOptions scene_options =
      scene::LoadSceneFile(std::string(XHMAP_SOURCE_DIR) + "/config/scenes/demo.yaml");
  const scene::Scene scene(scene_options);
  obstacle::FrameProcessor processor(options);
  const geometry::RollPitch tilt{scene_options.mounting.roll_rad, scene_options.mounting.pitch_rad};
  scene::Frame frame;
  for (int i = 0; i < kFrames; ++i) {
    const double t = i / kRateHz;
    scene.RenderInto(t, false, frame);
    processor.AddTilt(t, tilt);
    ASSERT_EQ(processor.Process(frame.disparity, scene_options.camera, t),
              obstacle::FrameOutcome::kPublished)
        << processor.refusal();
  }
  const grid::OccupancyGrid& grid = processor.pipeline_result().grid;
  const cv::Mat& discs = processor.disc_map();
  ASSERT_FALSE(discs.empty());
  // To look at it: XHMAP_PICTURES_DIR=/tmp/pictures.
  if (const char* dir = std::getenv("XHMAP_PICTURES_DIR")) {
    pictures::WritePng(std::string(dir) + "/paper_disc_map.png", discs);
  }
  EXPECT_EQ(processor.disc_map_message().encoding(), "mono8");
  EXPECT_EQ(processor.disc_map_message().data().size(), discs.total());
  // The crate (2.2 m), the walking box (3.2 m), the bin (4.5 m) and, once
  // it has come nearer, the cylinder lie in the paper's 1..5.3 m; each is
  // marked on the grid and drawn as discs.
  int inside = 0;
  for (const auto& o : frame.obstacles) {
    const Front f = FrontOf(o, scene_options.mounting);
    if (f.optical.z() > 5.3) continue;
    ++inside;
    SCOPED_TRACE("obstacle " + std::to_string(o.index));
    EXPECT_TRUE(GridMarksNear(grid, f.base));
    EXPECT_GT(DiscPixelsNear(discs, options.disc_map, f.optical.x(), f.optical.z()), 20);
  }
  EXPECT_GE(inside, 3);
  // Open floor between the camera and the crate is drawn empty and free.
  EXPECT_EQ(DiscPixelsNear(discs, options.disc_map, 0.0, 1.2), 0);
  int col = 0;
  int row = 0;
  ASSERT_TRUE(grid.CellOf(1.5, 0.0, col, row));
  EXPECT_EQ(grid.At(col, row), grid::kOccupancyFree);
  // Discs are the obstacles, not the picture.
  EXPECT_LT(cv::countNonZero(discs == pictures::kDiscMapDisc), discs.total() / 20);
  // Constant-position tracks: confirmed, with no velocity.
  int confirmed = 0;
  for (const auto& t : processor.tracks()) {
    if (!t.confirmed) continue;
    ++confirmed;
    EXPECT_EQ(t.velocity_mps, Eigen::Vector2d::Zero());
    EXPECT_EQ(t.velocity_covariance_m2ps2, Eigen::Matrix2d::Zero());
  }
  EXPECT_GE(confirmed, 3);
}

}  // namespace
}  // namespace xhmap
