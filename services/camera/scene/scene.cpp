#include "services/camera/scene/scene.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Geometry>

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

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("scene options: " + what);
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
  Require(RightCameraCentre(c, m).z() > 0.0, "the right camera must be above the floor");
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
    g.velocity_mps = b.velocity_mps;
    out.push_back(g);
  }
  for (const Cylinder& cy : o.cylinders) {
    GroundTruthObstacle g;
    g.index = index++;
    g.center_m = cy.center_m + cy.velocity_mps * time_s;
    g.footprint_m = Eigen::Vector2d::Constant(2.0 * cy.radius_m);
    g.height_m = cy.height_m;
    g.velocity_mps = cy.velocity_mps;
    out.push_back(g);
  }
  return out;
}

Scene::Scene(SceneOptions options) : options_(std::move(options)) {
  ValidateSceneOptions(options_);
  optical_to_base_ = OpticalToBaseRotation(options_.mounting);
  left_centre_ = LeftCameraCentre(options_.mounting);
  right_centre_ = RightCameraCentre(options_.camera, options_.mounting);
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
  const std::vector<Body> bodies = BodiesAt(options_, time_s);
  const View left = MakeView(c, optical_to_base_, left_centre_);

  frame.time_s = time_s;
  frame.obstacles = GroundTruthAt(options_, time_s);

  cv::Mat depth;
  Cast(left, bodies, c, depth, frame.label);

  if (with_images) {
    Shade(left, bodies, depth, frame.label, c.focal_px, frame.left);
    const View right = MakeView(c, optical_to_base_, right_centre_);
    cv::Mat right_depth, right_label;
    Cast(right, bodies, c, right_depth, right_label);
    Shade(right, bodies, right_depth, right_label, c.focal_px, frame.right);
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
