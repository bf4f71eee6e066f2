#ifndef XHMAP_TILT_TILT_OPTIONS_H_
#define XHMAP_TILT_TILT_OPTIONS_H_

#include <string>

#include "services/common/config/dictionary.h"
#include "services/common/geometry/frames.h"
#include "services/tilt/core/source_factory.h"
#include "services/tilt/core/tilt_estimator.h"

namespace xhmap::tilt {

// Everything the tilt service is configured with.
struct TiltOptions {
  double rate_hz = 50.0;  // [Hz] how often the service asks the source
  // header.frame_id of the Imu. Its orientation and acceleration are those
  // of base_link (the mounting rotation applied), so the frame is one whose
  // axes are base_link's.
  std::string frame_id = geometry::kImuFrame;
  // Parent of 'frame_id' in the transform published on rt/tf_static: the
  // IMU sits at 'position_m' in it [m], with base_link's axes (the readings
  // are already turned into them), so the rotation is the identity.
  std::string base_frame = geometry::kBaseFrame;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  SourceOptions source;
  TiltEstimatorOptions estimator;
};

// Reads tilt options from 'd', the top level of a file or its 'tilt:'
// section (see config/tilt.yaml). 'rate_hz', 'source' and the section of the
// chosen source are required, the rest has defaults; angles are in degrees
// in the file and radians in the struct. Sections of sources not chosen are
// still checked. Throws config::ConfigError naming the key path, the value
// and what was expected, also for keys below 'd' that are not options.
TiltOptions CreateTiltOptions(const config::Dictionary& d);

// Loads the file at 'path' and reads its 'tilt' section if it has one, its
// top level otherwise. Throws config::ConfigError.
TiltOptions LoadTiltOptionsFile(const std::string& path);

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_TILT_OPTIONS_H_
