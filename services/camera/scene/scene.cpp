#include "services/camera/scene/scene.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "services/camera/scene/floor.h"
#include "services/camera/scene/random.h"
#include "services/camera/scene/ray_cast.h"
#include "services/camera/scene/texture.h"
#include "services/common/geometry/angles.h"

namespace xhmap::scene {
namespace {

using geometry::kPi;

// Stream ids mixed into the frame seed so each kind of noise has its own
// generator.
constexpr std::uint64_t kDisparityStream = 0x1d15a;
constexpr std::uint64_t kLeftImageStream = 0x1ef7;
constexpr std::uint64_t kRightImageStream = 0x5197;

using geometry::kRadPerDeg;

// Bounds of the ground's shape and the roll motion (exclusive).
constexpr double kMaxSlopeRad = 80.0 * kRadPerDeg;
constexpr double kMaxCrossSlopeRad = 45.0 * kRadPerDeg;
constexpr double kMaxRollAmplitudeRad = 30.0 * kRadPerDeg;
constexpr double kMaxRollFrequencyHz = 50.0;  // inclusive

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("scene options: " + what);
}

// ", got <value>" for messages about one value.
std::string Got(double value) {
  std::ostringstream s;
  s << ", got " << value;
  return s.str();
}

void ValidateGround(const GroundOptions& g) {
  const auto finite = [](double x) { return std::isfinite(x); };
  for (std::size_t i = 0; i < g.segments.size(); ++i) {
    const FloorSegment& s = g.segments[i];
    const std::string at = "ground.segments[" + std::to_string(i) + "]";
    Require(finite(s.start_x_m), at + ".start_x_m must be finite" + Got(s.start_x_m));
    Require(finite(s.slope_rad) && std::abs(s.slope_rad) < kMaxSlopeRad,
            at + ".slope_rad must be within (-80, 80) deg" + Got(s.slope_rad));
    Require(finite(s.step_m), at + ".step_m must be finite" + Got(s.step_m));
    if (i > 0) {
      Require(s.start_x_m > g.segments[i - 1].start_x_m,
              at + ".start_x_m must be greater than the previous segment's (segments sorted by " +
                  "start_x_m)" + Got(s.start_x_m));
    }
  }
  Require(finite(g.cross_slope_rad) && std::abs(g.cross_slope_rad) < kMaxCrossSlopeRad,
          "ground.cross_slope_rad must be within (-45, 45) deg" + Got(g.cross_slope_rad));
  Require(!std::isnan(g.end_x_m) && g.end_x_m > 0.0,
          "ground.end_x_m must be positive (+inf: no end)" + Got(g.end_x_m));
}

void ValidateRollMotion(const RollMotion& r) {
  Require(std::isfinite(r.amplitude_rad) && r.amplitude_rad >= 0.0 &&
              r.amplitude_rad < kMaxRollAmplitudeRad,
          "roll_motion.amplitude_rad must be within [0, 30) deg" + Got(r.amplitude_rad));
  Require(std::isfinite(r.frequency_hz) && r.frequency_hz >= 0.0 &&
              r.frequency_hz <= kMaxRollFrequencyHz,
          "roll_motion.frequency_hz must be within [0, 50]" + Got(r.frequency_hz));
  Require(std::isfinite(r.phase_rad), "roll_motion.phase_rad must be finite" + Got(r.phase_rad));
}

// Whether 'p' [m] is above the floor under it (or has no floor under it).
bool AboveTheFloor(const GroundOptions& g, const Eigen::Vector3d& p) {
  return !(p.z() <= FloorHeightAt(g, p.x(), p.y()));
}

// The right camera's height h - B sin(roll) cos(pitch) is least at the ends
// of the roll range or where sin(roll) = 1 within it.
void RequireCamerasAboveTheFloor(const SceneOptions& o) {
  Require(AboveTheFloor(o.ground, LeftCameraCentre(o.mounting)),
          "the left camera must be above the floor");
  const double lo = o.mounting.roll_rad - o.roll_motion.amplitude_rad;
  const double hi = o.mounting.roll_rad + o.roll_motion.amplitude_rad;
  std::vector<double> rolls = {lo, hi};
  for (const double r : {-1.5 * kPi, 0.5 * kPi}) {
    if (r > lo && r < hi) rolls.push_back(r);
  }
  for (const double roll : rolls) {
    geometry::CameraMounting m = o.mounting;
    m.roll_rad = roll;
    Require(AboveTheFloor(o.ground, RightCameraCentre(o.camera, m)),
            "the right camera must be above the floor");
  }
}

}  // namespace

void ValidateSceneOptions(const SceneOptions& o) {
  const auto finite = [](double x) { return std::isfinite(x); };
  const geometry::StereoCamera& c = o.camera;
  Require(finite(c.focal_px) && c.focal_px > 0.0, "camera.focal_px must be positive");
  Require(finite(c.baseline_m) && c.baseline_m > 0.0, "camera.baseline_m must be positive");
  Require(finite(c.cx_px) && finite(c.cy_px), "camera.cx_px and cy_px must be finite");
  Require(c.width > 0 && c.height > 0, "camera.width and height must be positive");
  const geometry::CameraMounting& m = o.mounting;
  Require(finite(m.height_m) && m.height_m > 0.0, "mounting.height_m must be positive");
  Require(finite(m.pitch_rad) && std::abs(m.pitch_rad) < 0.5 * kPi,
          "mounting.pitch_rad must be within (-pi/2, pi/2)");
  Require(finite(m.roll_rad) && std::abs(m.roll_rad) <= kPi,
          "mounting.roll_rad must be within [-pi, pi]");
  ValidateGround(o.ground);
  ValidateRollMotion(o.roll_motion);
  RequireCamerasAboveTheFloor(o);
  Require(finite(o.max_range_m) && o.max_range_m > 0.0, "max_range_m must be positive");
  const NoiseOptions& n = o.noise;
  Require(finite(n.disparity_sigma_px) && n.disparity_sigma_px >= 0.0,
          "noise.disparity_sigma_px must be >= 0");
  Require(finite(n.dropout_fraction) && n.dropout_fraction >= 0.0 && n.dropout_fraction <= 1.0,
          "noise.dropout_fraction must be within [0, 1]");
  Require(finite(n.image_sigma) && n.image_sigma >= 0.0, "noise.image_sigma must be >= 0");
  for (std::size_t i = 0; i < o.boxes.size(); ++i) {
    const Box& b = o.boxes[i];
    const std::string at = "boxes[" + std::to_string(i) + "]";
    Require(b.center_m.allFinite() && b.velocity_mps.allFinite() && finite(b.yaw_rad),
            at + ": center_m, velocity_mps and yaw_rad must be finite");
    Require(b.size_m.allFinite() && (b.size_m.array() > 0.0).all(),
            at + ".size_m must be positive");
  }
  for (std::size_t i = 0; i < o.cylinders.size(); ++i) {
    const Cylinder& c2 = o.cylinders[i];
    const std::string at = "cylinders[" + std::to_string(i) + "]";
    Require(c2.center_m.allFinite() && c2.velocity_mps.allFinite(),
            at + ": center_m and velocity_mps must be finite");
    Require(finite(c2.radius_m) && c2.radius_m > 0.0, at + ".radius_m must be positive");
    Require(finite(c2.height_m) && c2.height_m > 0.0, at + ".height_m must be positive");
  }
  const std::size_t obstacles = o.boxes.size() + o.cylinders.size();
  Require(obstacles <= std::size_t(std::numeric_limits<std::uint16_t>::max() - kLabelObstacleBase),
          "too many obstacles for 16-bit labels");
}

Eigen::Vector3d LeftCameraCentre(const geometry::CameraMounting& m) {
  return geometry::BaseToCameraLink(m).translation_m;
}

Eigen::Vector3d RightCameraCentre(const geometry::StereoCamera& c,
                                  const geometry::CameraMounting& m) {
  return LeftCameraCentre(m) + c.baseline_m * OpticalToBaseRotation(m).col(0);
}

std::vector<GroundTruthObstacle> GroundTruthAt(const SceneOptions& o, double time_s) {
  std::vector<GroundTruthObstacle> out;
  out.reserve(o.boxes.size() + o.cylinders.size());
  int index = 0;
  for (const Box& b : o.boxes) {
    GroundTruthObstacle g;
    g.index = index++;
    g.center_m = b.center_m + b.velocity_mps * time_s;
    const double c = std::abs(std::cos(b.yaw_rad));
    const double s = std::abs(std::sin(b.yaw_rad));
    g.footprint_m =
        Eigen::Vector2d(c * b.size_m.x() + s * b.size_m.y(), s * b.size_m.x() + c * b.size_m.y());
    g.height_m = b.size_m.z();
    g.base_z_m = BaseHeightAt(o.ground, g.center_m.x(), g.center_m.y());
    g.velocity_mps = b.velocity_mps;
    out.push_back(g);
  }
  for (const Cylinder& cy : o.cylinders) {
    GroundTruthObstacle g;
    g.index = index++;
    g.center_m = cy.center_m + cy.velocity_mps * time_s;
    g.footprint_m = Eigen::Vector2d::Constant(2.0 * cy.radius_m);
    g.height_m = cy.height_m;
    g.base_z_m = BaseHeightAt(o.ground, g.center_m.x(), g.center_m.y());
    g.velocity_mps = cy.velocity_mps;
    out.push_back(g);
  }
  return out;
}

Scene::Scene(SceneOptions options) : options_(std::move(options)) {
  ValidateSceneOptions(options_);
  static_pose_ =
      CameraPose{OpticalToBaseRotation(options_.mounting), LeftCameraCentre(options_.mounting),
                 RightCameraCentre(options_.camera, options_.mounting)};
}

double Scene::RollAt(double time_s) const {
  const RollMotion& r = options_.roll_motion;
  return options_.mounting.roll_rad +
         r.amplitude_rad * std::sin(2.0 * kPi * r.frequency_hz * time_s + r.phase_rad);
}

Scene::CameraPose Scene::PoseAt(double time_s) const {
  if (options_.roll_motion.amplitude_rad == 0.0) return static_pose_;
  geometry::CameraMounting m = options_.mounting;
  m.roll_rad = RollAt(time_s);
  return CameraPose{OpticalToBaseRotation(m), LeftCameraCentre(m),
                    RightCameraCentre(options_.camera, m)};
}

int Scene::obstacle_count() const {
  return static_cast<int>(options_.boxes.size() + options_.cylinders.size());
}

Frame Scene::Render(double time_s, bool with_images) const {
  Frame frame;
  RenderInto(time_s, with_images, frame);
  return frame;
}

void Scene::RenderInto(double time_s, bool with_images, Frame& frame) const {
  const geometry::StereoCamera& c = options_.camera;
  const CameraPose pose = PoseAt(time_s);
  const Floor floor(options_.ground);
  const std::vector<Body> bodies = BodiesAt(options_, time_s);
  const View left = MakeView(c, pose.optical_to_base, pose.left_centre);

  frame.time_s = time_s;
  frame.roll_rad = RollAt(time_s);
  frame.obstacles = GroundTruthAt(options_, time_s);

  cv::Mat depth;
  Cast(left, floor, bodies, c, depth, frame.label);

  if (with_images) {
    Shade(left, floor, bodies, depth, frame.label, c.focal_px, frame.left);
    const View right = MakeView(c, pose.optical_to_base, pose.right_centre);
    cv::Mat right_depth, right_label;
    Cast(right, floor, bodies, c, right_depth, right_label);
    Shade(right, floor, bodies, right_depth, right_label, c.focal_px, frame.right);
    AddImageNoise(options_.noise.image_sigma,
                  FrameSeed(options_.noise.seed, time_s, kLeftImageStream), frame.left);
    AddImageNoise(options_.noise.image_sigma,
                  FrameSeed(options_.noise.seed, time_s, kRightImageStream), frame.right);
  } else {
    frame.left.release();
    frame.right.release();
  }

  // Depth to disparity; too deep surfaces become no match.
  frame.disparity.create(c.height, c.width, CV_32FC1);
  const double fb = c.focal_px * c.baseline_m;
  const float max_depth = static_cast<float>(options_.max_range_m);
  for (int v = 0; v < c.height; ++v) {
    const float* d_row = depth.ptr<float>(v);
    std::uint16_t* l_row = frame.label.ptr<std::uint16_t>(v);
    float* out = frame.disparity.ptr<float>(v);
    for (int u = 0; u < c.width; ++u) {
      if (d_row[u] <= max_depth) {
        out[u] = static_cast<float>(fb / d_row[u]);
      } else {
        out[u] = 0.0f;
        l_row[u] = kLabelNone;
      }
    }
  }

  AddDisparityNoise(options_.noise, FrameSeed(options_.noise.seed, time_s, kDisparityStream),
                    frame.disparity);
}

}  // namespace xhmap::scene
