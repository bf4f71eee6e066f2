// The tracker on the demo scene: the shipped obstacle configuration run over
// 60 s of config/scenes/demo.yaml (two static and two moving obstacles, one
// passing in front of another), scored against the scene's ground truth:
// one id per object, velocity and position (front face) errors.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_options.h"
#include "services/camera/stereo/camera_core.h"
#include "services/camera/stereo/camera_options.h"
#include "services/common/config/dictionary.h"
#include "services/common/geometry/angles.h"
#include "services/common/geometry/frames.h"
#include "services/obstacle/frame_processor.h"
#include "services/obstacle/obstacle_options.h"

namespace xhmap {
namespace {

constexpr double kRateHz = 10.0;
constexpr double kDurationS = 60.0;
// From about 26.5 s the walking box and the approaching cylinder stand
// 0.3 m apart at the same depth: one group of the XH-map, until the
// cylinder leaves the view.
constexpr double kUntilMergeS = 26.0;
// An object counts as seen in a frame when this many of its pixels are.
constexpr int kVisiblePixels = 300;
// A confirmed track stands for the object whose front face is within this.
constexpr double kMatchM = 0.6;
// Velocity is scored once a track is this old.
constexpr double kSettledS = 3.0;

struct Truth {
  Eigen::Vector2d position;  // (Z, -X) of the front face centre, as tracks are
  Eigen::Vector2d velocity;  // the same axes [m/s]
};

// The front face centre of obstacle 'o' (boxes: the near side of the
// footprint; cylinders: the centroid of the half the camera sees, pi/4 r
// from the axis towards the camera, along the ray from it), half way up, in
// the tracker's axes: x = optical Z, y = -optical X.
Truth TruthOf(const scene::GroundTruthObstacle& o, bool cylinder,
              const geometry::CameraMounting& mounting) {
  Eigen::Vector2d front(o.center_m.x() - 0.5 * o.footprint_m.x(), o.center_m.y());
  if (cylinder) {
    const Eigen::Vector2d towards_camera =
        (scene::LeftCameraCentre(mounting).head<2>() - o.center_m).normalized();
    front = o.center_m + 0.25 * geometry::kPi * 0.5 * o.footprint_m.x() * towards_camera;
  }
  const Eigen::Vector3d point(front.x(), front.y(), 0.5 * o.height_m);
  const Eigen::Matrix3d to_base = geometry::OpticalToBaseRotation(mounting);
  const Eigen::Vector3d optical = to_base.transpose() * (point - scene::LeftCameraCentre(mounting));
  const Eigen::Vector3d v_optical =
      to_base.transpose() * Eigen::Vector3d(o.velocity_mps.x(), o.velocity_mps.y(), 0.0);
  return {Eigen::Vector2d(optical.z(), -optical.x()),
          Eigen::Vector2d(v_optical.z(), -v_optical.x())};
}

struct ObjectScore {
  std::set<std::uint64_t> ids;
  int seen_frames = 0;
  int tracked_frames = 0;
  double max_velocity_error = 0.0;
  double sum_velocity_error = 0.0;
  int velocity_frames = 0;
  double max_position_error = 0.0;
  double sum_position_error = 0.0;

  double mean_velocity_error() const {
    return velocity_frames > 0 ? sum_velocity_error / velocity_frames : 0.0;
  }
  double mean_position_error() const {
    return tracked_frames > 0 ? sum_position_error / tracked_frames : 0.0;
  }
};

// Scores of the tracks over [0, until_s) of the demo scene, per obstacle
// (boxes first, then cylinders), printed.
enum class Disparity {
  kExact,    // the scene's own (with its configured noise)
  kMatched,  // config/camera.yaml: the textured pair matched with StereoBM, as the demo runs
};

std::vector<ObjectScore> RunDemoScene(double until_s, Disparity disparity) {
  const std::string root = XHMAP_SOURCE_DIR;
  const scene::SceneOptions scene_options = scene::LoadSceneFile(root + "/config/scenes/demo.yaml");
  const scene::Scene scene(scene_options);
  const auto config = config::Dictionary::LoadFile(root + "/config/obstacle.yaml");
  obstacle::ObstacleServiceOptions options =
      obstacle::CreateObstacleServiceOptions(config.GetDictionary("obstacle"), root + "/config");
  obstacle::FrameProcessor processor(options);
  const geometry::RollPitch tilt{scene_options.mounting.roll_rad, scene_options.mounting.pitch_rad};
  const int boxes = static_cast<int>(scene_options.boxes.size());
  std::vector<ObjectScore> scores(static_cast<std::size_t>(scene.obstacle_count()));
  scene::Frame frame;
  std::unique_ptr<stereo::DisparityPipeline> matcher;
  double rate_hz = kRateHz;
  if (disparity == Disparity::kMatched) {
    const auto camera_config = config::Dictionary::LoadFile(root + "/config/camera.yaml");
    const stereo::CameraOptions camera =
        stereo::CreateCameraOptions(camera_config.GetDictionary("camera"));
    rate_hz = camera.rate_hz;
    matcher = stereo::CreateDisparityPipeline(camera, nullptr);
  }
  stereo::DisparityFrame matched;
  const int frames = static_cast<int>(until_s * rate_hz);
  for (int i = 0; i < frames; ++i) {
    double t = i / rate_hz;
    if (matcher) {
      EXPECT_TRUE(matcher->Next(&matched));
      t = matched.time_s;
    }
    scene.RenderInto(t, false, frame);
    const cv::Mat& input = matcher ? matched.disparity : frame.disparity;
    processor.AddTilt(t, tilt);
    EXPECT_EQ(processor.Process(input, scene_options.camera, t), obstacle::FrameOutcome::kPublished)
        << processor.refusal();
    const auto& tracks = processor.tracks();
    for (const auto& o : frame.obstacles) {
      const int visible = cv::countNonZero(frame.label == scene::kLabelObstacleBase + o.index);
      if (visible < kVisiblePixels) continue;
      ObjectScore& s = scores[static_cast<std::size_t>(o.index)];
      ++s.seen_frames;
      const Truth truth = TruthOf(o, o.index >= boxes, scene_options.mounting);
      const tracking::TrackedObstacle* best = nullptr;
      double best_m = kMatchM;
      for (const auto& track : tracks) {
        const double m = (track.position_m - truth.position).norm();
        if (track.confirmed && m < best_m) {
          best_m = m;
          best = &track;
        }
      }
      if (best == nullptr) continue;
      ++s.tracked_frames;
      if (s.ids.insert(best->id).second) {
        std::printf("t = %.1f s: object %d is track %llu\n", t, o.index,
                    static_cast<unsigned long long>(best->id));
      }
      s.max_position_error = std::max(s.max_position_error, best_m);
      s.sum_position_error += best_m;
      if (best->age_s >= kSettledS) {
        const double e = (best->velocity_mps - truth.velocity).norm();
        s.max_velocity_error = std::max(s.max_velocity_error, e);
        s.sum_velocity_error += e;
        ++s.velocity_frames;
      }
    }
  }
  std::printf("demo scene, %.0f s at %.0f Hz, %s disparity:\n", until_s, rate_hz,
              disparity == Disparity::kMatched ? "StereoBM" : "exact");
  for (std::size_t k = 0; k < scores.size(); ++k) {
    const ObjectScore& s = scores[k];
    std::string ids;
    for (auto id : s.ids) ids += " " + std::to_string(id);
    std::printf(
        "  object %zu: seen %d frames, tracked %d, ids%s; position error mean %.3f max %.3f m; "
        "velocity error mean %.3f max %.3f m/s (%d frames)\n",
        k, s.seen_frames, s.tracked_frames, ids.c_str(), s.mean_position_error(),
        s.max_position_error, s.mean_velocity_error(), s.max_velocity_error, s.velocity_frames);
  }
  return scores;
}

// The targets: one id per object (the bin keeps its own while the walking
// box passes in front of it, the walking box and the cylinder theirs while
// they are one group and after), velocity within 0.03 m/s on average once a
// track is 3 s old, position within 0.1 m of the visible front on average;
// every object tracked in at least 'tracked_fraction' of the frames it is
// seen in, less 'untracked_frames'.
void ExpectTargets(const std::vector<ObjectScore>& scores, double tracked_fraction,
                   int untracked_frames) {
  for (std::size_t k = 0; k < scores.size(); ++k) {
    SCOPED_TRACE("object " + std::to_string(k));
    EXPECT_EQ(scores[k].ids.size(), 1u);
    EXPECT_GE(scores[k].tracked_frames,
              tracked_fraction * scores[k].seen_frames - untracked_frames);
    EXPECT_LE(scores[k].mean_velocity_error(), 0.03);
    EXPECT_LE(scores[k].mean_position_error(), 0.1);
  }
}

// Until the walking box and the cylinder meet, every object is tracked in
// all but its first frames.
TEST(TrackingSceneTest, ExactDisparityUntilTheMovingObstaclesMeet) {
  ExpectTargets(RunDemoScene(kUntilMergeS, Disparity::kExact), 1.0, 5);
}

// The whole minute, merge included: while merged, both tracks coast on
// their velocity; the side face the walking box shows beside the group is
// too small a part of it to move its track (min_pixel_fraction).
TEST(TrackingSceneTest, ExactDisparityWholeRun) {
  ExpectTargets(RunDemoScene(kDurationS, Disparity::kExact), 1.0, 20);
}

// As the demo runs, StereoBM matching the textured pair at 15 Hz: its
// disparity is noisier at range and behind the walking box's edges, and the
// left image's first num_disparities (64) columns have none, so the
// obstacles leaving the view on the left are lost there before the scene's
// labels stop counting them (the cylinder in 106 of its 482 frames).
TEST(TrackingSceneTest, StereoBmWholeRun) {
  ExpectTargets(RunDemoScene(kDurationS, Disparity::kMatched), 0.75, 0);
}

}  // namespace
}  // namespace xhmap
