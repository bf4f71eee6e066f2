#include "services/camera/scene/scene_options.h"
#include "services/common/geometry/angles.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace xhmap::scene {
namespace {

using config::Dictionary;
using config::Range;

// Limits that keep a scene renderable and catch unit mistakes (a pitch in
// degrees written as radians, a size in millimetres).
constexpr double kMaxTiltDeg = 60.0;
constexpr double kMaxRollDeg = 90.0;
constexpr double kMaxYawDeg = 360.0;
constexpr double kMaxCoordinateM = 1000.0;
constexpr double kMaxSpeedMps = 50.0;
constexpr double kMinSizeM = 0.01;
constexpr double kMaxSizeM = 100.0;
// The shape of the floor and the roll motion; angles exclusive.
constexpr double kMaxSlopeDeg = 80.0;
constexpr double kMaxCrossSlopeDeg = 45.0;
constexpr double kMaxStepM = 10.0;
constexpr double kMinEndM = 0.001;
constexpr double kMaxRollAmplitudeDeg = 30.0;
constexpr double kMaxRollFrequencyHz = 50.0;

std::string Number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// An angle given either in radians ('<name>_rad') or degrees ('<name>_deg'),
// never both; 0 when neither is present. Returns radians.
double GetAngle(const Dictionary& d, const std::string& name, double max_deg) {
  const std::string rad_key = name + "_rad";
  const std::string deg_key = name + "_deg";
  if (d.Has(rad_key) && d.Has(deg_key)) {
    throw d.Error(deg_key, "give " + rad_key + " or " + deg_key + ", not both");
  }
  if (d.Has(deg_key)) return d.GetDouble(deg_key, {-max_deg, max_deg}) * geometry::kRadPerDeg;
  const double max_rad = max_deg * geometry::kRadPerDeg;
  return d.GetDouble(rad_key, 0.0, {-max_rad, max_rad});
}

// As GetAngle, with |angle| < limit_deg (the limit itself refused).
double GetAngleBelow(const Dictionary& d, const std::string& name, double limit_deg) {
  const double angle = GetAngle(d, name, limit_deg);
  if (std::abs(angle) >= limit_deg * geometry::kRadPerDeg) {
    const bool deg = d.Has(name + "_deg");
    throw d.Error(name + (deg ? "_deg" : "_rad"),
                  "got " + Number(deg ? angle / geometry::kRadPerDeg : angle) +
                      ", expected an angle within (-" + Number(limit_deg) + ", " +
                      Number(limit_deg) + ") deg, the bounds excluded");
  }
  return angle;
}

Eigen::Vector2d GetVector2(const Dictionary& d, const std::string& key, Range<double> range) {
  const std::vector<double> v = d.GetDoubleList(key, 2, range);
  return {v[0], v[1]};
}

Eigen::Vector2d GetVelocity(const Dictionary& d) {
  if (!d.Has("velocity_mps")) return Eigen::Vector2d::Zero();
  return GetVector2(d, "velocity_mps", {-kMaxSpeedMps, kMaxSpeedMps});
}

geometry::StereoCamera CreateCamera(const Dictionary& d) {
  geometry::StereoCamera c;
  c.width = d.GetInt("width", {16, 16384});
  c.height = d.GetInt("height", {16, 16384});
  c.focal_px = d.GetDouble("focal_px", {1.0, 1e5});
  c.baseline_m = d.GetDouble("baseline_m", {1e-3, 10.0});
  // The principal point lies within the image.
  c.cx_px = d.GetDouble("cx_px", {0.0, c.width - 1.0});
  c.cy_px = d.GetDouble("cy_px", {0.0, c.height - 1.0});
  return c;
}

NoiseOptions CreateNoise(const Dictionary& d) {
  NoiseOptions n;
  n.disparity_sigma_px = d.GetDouble("disparity_sigma_px", 0.0, {0.0, 10.0});
  n.dropout_fraction = d.GetDouble("dropout_fraction", 0.0, {0.0, 1.0});
  n.image_sigma = d.GetDouble("image_sigma", 0.0, {0.0, 64.0});
  n.seed = static_cast<std::uint64_t>(d.GetInt("seed", 1, Range<int>::AtLeast(0)));
  return n;
}

Box CreateBox(const Dictionary& d) {
  Box b;
  b.center_m = GetVector2(d, "center_m", {-kMaxCoordinateM, kMaxCoordinateM});
  const std::vector<double> size = d.GetDoubleList("size_m", 3, {kMinSizeM, kMaxSizeM});
  b.size_m = Eigen::Vector3d(size[0], size[1], size[2]);
  b.yaw_rad = GetAngle(d, "yaw", kMaxYawDeg);
  b.velocity_mps = GetVelocity(d);
  return b;
}

Cylinder CreateCylinder(const Dictionary& d) {
  Cylinder c;
  c.center_m = GetVector2(d, "center_m", {-kMaxCoordinateM, kMaxCoordinateM});
  c.radius_m = d.GetDouble("radius_m", {kMinSizeM, kMaxSizeM});
  c.height_m = d.GetDouble("height_m", {kMinSizeM, kMaxSizeM});
  c.velocity_mps = GetVelocity(d);
  return c;
}

FloorSegment CreateFloorSegment(const Dictionary& d) {
  FloorSegment s;
  s.start_x_m = d.GetDouble("start_x_m", {-kMaxCoordinateM, kMaxCoordinateM});
  s.slope_rad = GetAngleBelow(d, "slope", kMaxSlopeDeg);
  s.step_m = d.GetDouble("step_m", 0.0, {-kMaxStepM, kMaxStepM});
  return s;
}

GroundOptions CreateGround(const Dictionary& d) {
  GroundOptions g;
  if (d.Has("segments")) {
    const std::vector<Dictionary> segments = d.GetDictionaryList("segments");
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const FloorSegment s = CreateFloorSegment(segments[i]);
      if (i > 0 && s.start_x_m <= g.segments.back().start_x_m) {
        throw segments[i].Error("start_x_m", "got " + Number(s.start_x_m) +
                                                 ", expected more than the previous segment's " +
                                                 Number(g.segments.back().start_x_m) +
                                                 " (segments are sorted along x)");
      }
      g.segments.push_back(s);
    }
  }
  g.cross_slope_rad = GetAngleBelow(d, "cross_slope", kMaxCrossSlopeDeg);
  g.end_x_m = d.GetDouble("end_x_m", g.end_x_m, {kMinEndM, kMaxCoordinateM});
  return g;
}

RollMotion CreateRollMotion(const Dictionary& d) {
  RollMotion r;
  if (!d.Has("amplitude_deg") && !d.Has("amplitude_rad")) {
    throw d.Error("amplitude_deg", "missing: give amplitude_deg or amplitude_rad");
  }
  r.amplitude_rad = GetAngleBelow(d, "amplitude", kMaxRollAmplitudeDeg);
  if (r.amplitude_rad < 0.0) {
    const bool deg = d.Has("amplitude_deg");
    throw d.Error(deg ? "amplitude_deg" : "amplitude_rad",
                  "got " + Number(deg ? r.amplitude_rad / geometry::kRadPerDeg : r.amplitude_rad) +
                      ", expected an amplitude >= 0");
  }
  r.frequency_hz = d.GetDouble("frequency_hz", {0.0, kMaxRollFrequencyHz});
  r.phase_rad = GetAngle(d, "phase", kMaxYawDeg);
  return r;
}

}  // namespace

geometry::CameraMounting CreateMountingOptions(const Dictionary& d) {
  geometry::CameraMounting m;
  m.height_m = d.GetDouble("height_m", {0.01, 10.0});
  m.pitch_rad = GetAngle(d, "pitch", kMaxTiltDeg);
  m.roll_rad = GetAngle(d, "roll", kMaxRollDeg);
  return m;
}

SceneOptions CreateSceneOptions(const Dictionary& d) {
  SceneOptions o;
  o.camera = CreateCamera(d.GetDictionary("camera"));
  const Dictionary mounting = d.GetDictionary("mounting");
  o.mounting = CreateMountingOptions(mounting);
  if (const auto motion = mounting.GetOptionalDictionary("roll_motion")) {
    o.roll_motion = CreateRollMotion(*motion);
  }
  if (const auto ground = d.GetOptionalDictionary("ground")) o.ground = CreateGround(*ground);
  if (const auto noise = d.GetOptionalDictionary("noise")) o.noise = CreateNoise(*noise);
  o.max_range_m = d.GetDouble("max_range_m", o.max_range_m, {0.1, 1000.0});
  if (d.Has("boxes")) {
    for (const Dictionary& b : d.GetDictionaryList("boxes")) o.boxes.push_back(CreateBox(b));
  }
  if (d.Has("cylinders")) {
    for (const Dictionary& c : d.GetDictionaryList("cylinders")) {
      o.cylinders.push_back(CreateCylinder(c));
    }
  }
  // Rules across values (e.g. a strongly rolled camera whose right eye sits
  // below the floor).
  try {
    ValidateSceneOptions(o);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(d.source() + ": " + e.what());
  }
  return o;
}

SceneOptions LoadSceneFile(const std::string& path) {
  const Dictionary d = Dictionary::LoadFile(path);
  SceneOptions o = CreateSceneOptions(d);
  d.CheckAllKeysUsed();
  return o;
}

}  // namespace xhmap::scene
