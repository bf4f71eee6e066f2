#include "services/tilt/core/iio_source.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>
#include <vector>

#include "services/common/text/fields.h"
#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {
namespace {

namespace fs = std::filesystem;

constexpr std::array<char, 3> kAxes = {'x', 'y', 'z'};

// The trimmed content of a sysfs attribute, or nullopt when it does not
// exist. Throws when it exists but cannot be read.
std::optional<std::string> ReadOptional(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  if (fs::is_directory(path, ec)) {
    throw TiltSourceError(path + ": is a folder, expected a sysfs attribute file");
  }
  std::ifstream in(path);
  if (!in) throw TiltSourceError(path + ": cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw TiltSourceError(path + ": read error");
  return text::Trim(text.str());
}

std::string ReadRequired(const std::string& path) {
  std::optional<std::string> text = ReadOptional(path);
  if (!text) throw TiltSourceError(path + ": missing (no such file)");
  return *text;
}

double ParseNumber(const std::string& path, const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty() || !std::isfinite(value)) {
    throw TiltSourceError(path + ": expected a number, got '" + text + "'");
  }
  return value;
}

long long ParseInteger(const std::string& path, const std::string& text) {
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) {
    throw TiltSourceError(path + ": expected an integer, got '" + text + "'");
  }
  return value;
}

// Per-axis attribute if present, else the shared one, else nullopt.
std::optional<double> ReadChannelAttribute(const std::string& device, char axis,
                                           const std::string& attribute, std::string* used) {
  const std::string per_axis = device + "/in_accel_" + axis + "_" + attribute;
  if (auto text = ReadOptional(per_axis)) {
    *used = per_axis;
    return ParseNumber(per_axis, *text);
  }
  const std::string shared = device + "/in_accel_" + attribute;
  if (auto text = ReadOptional(shared)) {
    *used = shared;
    return ParseNumber(shared, *text);
  }
  return std::nullopt;
}

}  // namespace

std::string FindIioDevice(const std::string& devices_root, const std::string& name) {
  std::error_code ec;
  if (!fs::is_directory(devices_root, ec)) {
    throw TiltSourceError(devices_root + ": no such folder (looking for IIO device '" + name +
                          "')");
  }
  std::vector<std::string> matches;
  std::vector<std::string> seen;
  for (const auto& entry : fs::directory_iterator(devices_root, ec)) {
    const std::string name_path = (entry.path() / "name").string();
    std::optional<std::string> content;
    try {
      content = ReadOptional(name_path);
    } catch (const TiltSourceError&) {
      continue;  // an unreadable device is not the one asked for
    }
    if (!content) continue;
    seen.push_back(*content);
    if (*content == text::Trim(name)) matches.push_back(entry.path().string());
  }
  if (ec) throw TiltSourceError(devices_root + ": cannot be listed: " + ec.message());
  std::sort(matches.begin(), matches.end());
  if (matches.empty()) {
    std::sort(seen.begin(), seen.end());
    std::string list;
    for (const auto& s : seen) list += (list.empty() ? "" : ", ") + s;
    throw TiltSourceError(devices_root + ": no IIO device named '" + name +
                          "' (found: " + (list.empty() ? "none" : list) + ")");
  }
  if (matches.size() > 1) {
    throw TiltSourceError(devices_root + ": " + std::to_string(matches.size()) +
                          " IIO devices are named '" + name + "' (" + matches.front() + ", " +
                          matches[1] + "...); give the device folder instead");
  }
  return matches.front();
}

IioTiltSource::IioTiltSource(const IioSourceOptions& options) {
  device_path_ = options.device_path.empty() ? FindIioDevice(options.devices_root, options.name)
                                             : options.device_path;
  std::error_code ec;
  if (!fs::is_directory(device_path_, ec)) {
    throw TiltSourceError(device_path_ + ": no such IIO device folder");
  }
  for (std::size_t i = 0; i < kAxes.size(); ++i) {
    const char axis = kAxes[i];
    raw_paths_[i] = device_path_ + "/in_accel_" + axis + "_raw";
    std::string used;
    const std::optional<double> scale = ReadChannelAttribute(device_path_, axis, "scale", &used);
    if (!scale) {
      throw TiltSourceError(device_path_ + ": neither in_accel_" + axis +
                            "_scale nor in_accel_scale exists (the scale to m/s^2 is required)");
    }
    if (!(*scale > 0.0)) {
      std::ostringstream problem;
      problem << used << ": the scale must be positive, got " << *scale;
      throw TiltSourceError(problem.str());
    }
    scale_[static_cast<Eigen::Index>(i)] = *scale;
    offset_[static_cast<Eigen::Index>(i)] =
        ReadChannelAttribute(device_path_, axis, "offset", &used).value_or(0.0);
  }
  ReadAccel();  // fail now rather than on the first sample
}

Eigen::Vector3d IioTiltSource::ReadAccel() const {
  Eigen::Vector3d accel;
  for (std::size_t i = 0; i < kAxes.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const long long raw = ParseInteger(raw_paths_[i], ReadRequired(raw_paths_[i]));
    accel[k] = (static_cast<double>(raw) + offset_[k]) * scale_[k];
  }
  return accel;
}

std::optional<TiltSample> IioTiltSource::Next(double now_s) {
  TiltSample s;
  s.stamp_s = now_s;
  s.accel_mps2 = ReadAccel();
  s.has_accel = true;
  geometry::RollPitch rp;
  if (RollPitchFromAccel(s.accel_mps2, &rp) == SampleStatus::kOk) {
    s.roll_rad = rp.roll_rad;
    s.pitch_rad = rp.pitch_rad;
  }
  return s;
}

}  // namespace xhmap::tilt
