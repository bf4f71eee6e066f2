#ifndef XHMAP_TILT_IIO_SOURCE_H_
#define XHMAP_TILT_IIO_SOURCE_H_

#include <array>
#include <string>

#include <Eigen/Core>

#include "services/tilt/core/tilt_source.h"

namespace xhmap::tilt {

// Default folder holding the Linux IIO devices.
inline constexpr const char* kIioDevicesRoot = "/sys/bus/iio/devices";

struct IioSourceOptions {
  // Device folder, e.g. /sys/bus/iio/devices/iio:device0. When empty the
  // device is looked up by 'name' below 'devices_root'.
  std::string device_path;
  std::string devices_root = kIioDevicesRoot;
  std::string name;  // content of the device's 'name' file, e.g. "lis3dh"
};

// Returns the folder below 'devices_root' whose 'name' file holds 'name'
// (surrounding white space ignored). Throws TiltSourceError when none or
// more than one matches.
std::string FindIioDevice(const std::string& devices_root, const std::string& name);

// An accelerometer read through the Linux IIO sysfs interface:
//   a_i = (in_accel_i_raw + offset_i) * scale_i   [m/s^2], i in {x, y, z},
// with scale_i from in_accel_i_scale, else the shared in_accel_scale
// (one of them is required), and offset_i from in_accel_i_offset, else
// in_accel_offset, else 0. Scales and offsets are read once on
// construction; the raw values on every Next(). The device's own axes are
// the sensor frame.
class IioTiltSource : public TiltSource {
 public:
  // Resolves the device, reads the calibration and one raw sample; throws
  // TiltSourceError naming the file that is missing or malformed.
  explicit IioTiltSource(const IioSourceOptions& options);

  // One reading stamped 'now_s'. A reading too small to give a direction
  // (free fall) comes with roll and pitch 0 and is refused by TiltEstimator.
  // Throws TiltSourceError if a raw file cannot be read or parsed.
  std::optional<TiltSample> Next(double now_s) override;

  const std::string& device_path() const { return device_path_; }
  const Eigen::Vector3d& scale() const { return scale_; }
  const Eigen::Vector3d& offset() const { return offset_; }

  // The specific force [m/s^2] in the device's axes, read now.
  Eigen::Vector3d ReadAccel() const;

 private:
  std::string device_path_;
  std::array<std::string, 3> raw_paths_;
  Eigen::Vector3d scale_ = Eigen::Vector3d::Ones();
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_IIO_SOURCE_H_
