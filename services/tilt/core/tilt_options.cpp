#include "services/tilt/core/tilt_options.h"

#include <cmath>
#include <sstream>
#include <vector>

#include <Eigen/SVD>

#include "services/common/config/frame_id_option.h"
#include "services/common/config/replay_option.h"
#include "services/common/geometry/angles.h"
#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {
namespace {

using config::Dictionary;
using config::Range;

// Largest |pitch| the simulated source may reach [deg]; beyond it roll is
// ill-defined.
constexpr double kMaxSimulatedPitch_deg = 89.0;
// How far a configured mounting matrix may be from a rotation (max abs entry
// of R^T R - I, and |det R - 1|), allowing for numbers written with 4 digits.
constexpr double kRotationTolerance = 1e-3;

std::string Number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

AxisMotion ReadAxisMotion(const Dictionary& d, Range<double> offset_deg,
                          Range<double> amplitude_deg, double max_reach_deg) {
  AxisMotion m;
  const double offset = d.GetDouble("offset_deg", 0.0, offset_deg);
  const double amplitude = d.GetDouble("amplitude_deg", 0.0, amplitude_deg);
  m.frequency_hz = d.GetDouble("frequency_hz", 0.0, {0.0, 100.0});
  m.phase_rad = d.GetDouble("phase_deg", 0.0, {-360.0, 360.0}) * geometry::kRadPerDeg;
  if (std::abs(offset) + amplitude > max_reach_deg) {
    throw d.Error("amplitude_deg", "|offset_deg| + amplitude_deg must not exceed " +
                                       Number(max_reach_deg) + ", got " + Number(offset) + " and " +
                                       Number(amplitude));
  }
  m.offset_rad = offset * geometry::kRadPerDeg;
  m.amplitude_rad = amplitude * geometry::kRadPerDeg;
  return m;
}

SimulatedSourceOptions ReadSimulated(const Dictionary& d) {
  SimulatedSourceOptions o;
  if (auto roll = d.GetOptionalDictionary("roll")) {
    o.roll = ReadAxisMotion(*roll, {-180.0, 180.0}, {0.0, 180.0}, 360.0);
  }
  if (auto pitch = d.GetOptionalDictionary("pitch")) {
    o.pitch = ReadAxisMotion(*pitch, {-kMaxSimulatedPitch_deg, kMaxSimulatedPitch_deg},
                             {0.0, kMaxSimulatedPitch_deg}, kMaxSimulatedPitch_deg);
  }
  o.noise_std_rad = d.GetDouble("noise_deg", 0.0, {0.0, 30.0}) * geometry::kRadPerDeg;
  o.seed = static_cast<std::uint64_t>(d.GetInt("seed", 1, Range<int>::AtLeast(0)));
  o.lag_s = d.GetDouble("lag_s", o.lag_s, {0.0, 10.0});
  return o;
}

CsvSourceOptions ReadCsv(const Dictionary& d) {
  CsvSourceOptions o;
  o.path = d.GetString("path");
  if (o.path.empty()) throw d.Error("path", "got '', expected the path of a tilt log");
  o.loop = d.GetBool("loop", false);
  return o;
}

IioSourceOptions ReadIio(const Dictionary& d) {
  IioSourceOptions o;
  o.device_path = d.GetString("device", "");
  o.name = d.GetString("name", "");
  o.devices_root = d.GetString("devices_root", kIioDevicesRoot);
  if (o.device_path.empty() == o.name.empty()) {
    throw d.Error(o.device_path.empty() ? "device" : "name",
                  "give exactly one of 'device' (a device folder) or 'name' (to look it up)");
  }
  if (o.devices_root.empty()) throw d.Error("devices_root", "got '', expected a folder");
  return o;
}

Eigen::Matrix3d ReadMounting(const Dictionary& d) {
  if (d.Has("matrix")) {
    for (const char* key : {"roll_deg", "pitch_deg", "yaw_deg"}) {
      if (d.Has(key)) {
        throw d.Error("matrix", std::string("give either 'matrix' or roll/pitch/yaw, not both (") +
                                    key + " is set too)");
      }
    }
    const std::vector<double> v = d.GetDoubleList("matrix", 9, {-1.0, 1.0});
    Eigen::Matrix3d m;
    m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    const double orthogonality =
        (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    const double det = m.determinant();
    if (orthogonality > kRotationTolerance || std::abs(det - 1.0) > kRotationTolerance) {
      throw d.Error("matrix",
                    "is not a rotation (rows must be orthonormal with determinant +1; "
                    "got max |R^T R - I| = " +
                        Number(orthogonality) + ", det = " + Number(det) + ")");
    }
    // Nearest rotation, so rounding in the file does not scale readings.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return svd.matrixU() * svd.matrixV().transpose();
  }
  const double roll = d.GetDouble("roll_deg", 0.0, {-180.0, 180.0});
  const double pitch = d.GetDouble("pitch_deg", 0.0, {-90.0, 90.0});
  const double yaw = d.GetDouble("yaw_deg", 0.0, {-180.0, 180.0});
  return geometry::RotationFromRollPitchYaw(
      roll * geometry::kRadPerDeg, pitch * geometry::kRadPerDeg, yaw * geometry::kRadPerDeg);
}

void ReadFilter(const Dictionary& d, double rate_hz, TiltEstimatorOptions* o) {
  LowPassOptions& f = o->filter;
  f.cutoff_hz = d.GetDouble("cutoff_hz", f.cutoff_hz, {0.0, 1000.0});
  if (f.cutoff_hz >= 0.5 * rate_hz) {
    throw d.Error("cutoff_hz", "got " + Number(f.cutoff_hz) +
                                   ", expected 0 (off) or below half of rate_hz (" +
                                   Number(0.5 * rate_hz) + ")");
  }
  f.variance_time_constant_s =
      d.GetDouble("variance_time_constant_s", f.variance_time_constant_s, {0.0, 3600.0});
  f.initial_std_rad =
      d.GetDouble("initial_std_deg", f.initial_std_rad / geometry::kRadPerDeg, {0.0, 90.0}) *
      geometry::kRadPerDeg;
  f.min_std_rad = d.GetDouble("min_std_deg", f.min_std_rad / geometry::kRadPerDeg, {0.0, 10.0}) *
                  geometry::kRadPerDeg;
  o->max_accel_deviation_mps2 =
      d.GetDouble("max_accel_deviation_mps2", o->max_accel_deviation_mps2, {0.0, 100.0});
}

}  // namespace

TiltOptions CreateTiltOptions(const Dictionary& d) {
  TiltOptions o;
  const std::string kind = d.GetChoice("source", {"simulated", "csv", "iio", "mcap"});
  // A recording plays at its own times: rate_hz is only the filter's.
  o.rate_hz = kind == "mcap" ? d.GetDouble("rate_hz", 50.0, {0.1, 1000.0})
                             : d.GetDouble("rate_hz", {0.1, 1000.0});
  o.frame_id = config::GetFrameId(d, "frame_id", o.frame_id);
  o.base_frame = config::GetFrameId(d, "base_frame", o.base_frame);
  if (o.base_frame == o.frame_id) {
    throw d.Error("base_frame", "is '" + o.base_frame + "', the frame_id itself");
  }
  o.source.kind = kind == "csv"    ? SourceKind::kCsv
                  : kind == "iio"  ? SourceKind::kIio
                  : kind == "mcap" ? SourceKind::kMcap
                                   : SourceKind::kSimulated;

  // The chosen source's section is required; the others are checked if present.
  auto section = [&d, &kind](const char* key) {
    return kind == key ? std::optional<Dictionary>(d.GetDictionary(key))
                       : d.GetOptionalDictionary(key);
  };
  if (auto s = section("simulated")) o.source.simulated = ReadSimulated(*s);
  if (auto s = section("csv")) o.source.csv = ReadCsv(*s);
  if (auto s = section("iio")) o.source.iio = ReadIio(*s);
  if (auto s = section("mcap")) {
    o.source.mcap =
        config::ReadReplayOptions(*s, config::ReplaySource{"/tilt/imu", "sensor_msgs/msg/Imu"});
  }

  if (auto m = d.GetOptionalDictionary("mounting")) {
    o.estimator.sensor_to_body = ReadMounting(*m);
    if (m->Has("xyz_m")) {
      const std::vector<double> xyz = m->GetDoubleList("xyz_m", 3, {-100.0, 100.0});
      o.position_m = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    }
  }
  if (auto f = d.GetOptionalDictionary("filter")) {
    ReadFilter(*f, o.rate_hz, &o.estimator);
  } else if (o.estimator.filter.cutoff_hz >= 0.5 * o.rate_hz) {
    throw d.Error("filter", "the default cut-off of " + Number(o.estimator.filter.cutoff_hz) +
                                " Hz needs rate_hz above " +
                                Number(2.0 * o.estimator.filter.cutoff_hz) +
                                "; set filter.cutoff_hz");
  }
  d.CheckAllKeysUsed();
  return o;
}

TiltOptions LoadTiltOptionsFile(const std::string& path) {
  const Dictionary root = Dictionary::LoadFile(path);
  if (root.Has("tilt")) return CreateTiltOptions(root.GetDictionary("tilt"));
  return CreateTiltOptions(root);
}

}  // namespace xhmap::tilt
