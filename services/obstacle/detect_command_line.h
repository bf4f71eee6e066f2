#ifndef XHMAP_OBSTACLE_DETECT_COMMAND_LINE_H_
#define XHMAP_OBSTACLE_DETECT_COMMAND_LINE_H_

#include <cmath>
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "services/common/geometry/roll_pitch.h"
#include "services/common/program/disparity_options.h"
#include "services/obstacle/detect_output.h"

namespace xhmap::obstacle {

// Exit statuses of xhmap-detect besides 0 and program::kExitUsage (2: bad
// arguments, configuration or input file).
inline constexpr int kDetectExitWrite = 3;  // the output cannot be written
inline constexpr int kDetectExitOther = 4;  // anything else (out of memory, ...)

// The command line of xhmap-detect.
struct DetectArguments {
  std::string config_path = "config/obstacle.yaml";
  std::string pipeline_path;  // replaces the configuration's pipeline_file
  std::string output_dir;
  bool summary = false;
  RowFormat format = RowFormat::kCsv;
  // Camera of disparity files [px], [m]; an MCAP's frames carry f and B.
  double focal_px = NAN;
  double baseline_m = NAN;
  double cx_px = NAN;  // NaN: the configuration's, else the image centre
  double cy_px = NAN;
  // Set when --roll or --pitch is given: every frame has this tilt.
  std::optional<geometry::RollPitch> fixed_tilt;
  double rate_hz = 10.0;  // stamps of file frames: frame i at i / rate
  std::size_t progress_every = 10;
  program::DisparityFileOptions files;
  std::vector<std::string> inputs;  // as ExpandInputs returns them
};

// Parses and checks the arguments after the program name. Returns
// std::nullopt when the program goes on, else its exit status: 0 after
// --help (on 'out'), 2 for a command line it cannot use, reported on 'err'
// as one line naming the option or the input file.
std::optional<int> ParseDetectCommandLine(const std::vector<std::string>& args, DetectArguments* a,
                                          std::ostream& out, std::ostream& err);

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_DETECT_COMMAND_LINE_H_
