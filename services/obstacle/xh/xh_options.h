#ifndef XHMAP_XH_XH_OPTIONS_H_
#define XHMAP_XH_XH_OPTIONS_H_

#include <string>

#include "services/common/config/dictionary.h"
#include "services/obstacle/xh/floor_calibration.h"
#include "services/obstacle/xh/pipeline.h"

namespace xhmap::xh {

// Reads the pipeline section (see config/pipeline.yaml). Every value is
// range-checked and relations between values are checked too; errors are
// config::ConfigError naming the key path. In 'calibrated' floor mode the
// floor calibration file is loaded, a relative path being taken from the
// directory of the file the dictionary came from. Unknown keys are left for
// the caller's CheckAllKeysUsed.
PipelineOptions CreatePipelineOptions(const config::Dictionary& dictionary);

// LoadFile + CreatePipelineOptions + CheckAllKeysUsed.
PipelineOptions LoadPipelineOptions(const std::string& path);

// Floor calibration files as xhmap-calibrate writes them. Load throws
// config::ConfigError; Save throws std::runtime_error when the file cannot
// be written.
FloorCalibration LoadFloorCalibration(const std::string& path);
void SaveFloorCalibration(const std::string& path, const FloorCalibration& calibration);

// The calibration file's text (what SaveFloorCalibration writes).
std::string FloorCalibrationYaml(const FloorCalibration& calibration);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_XH_OPTIONS_H_
