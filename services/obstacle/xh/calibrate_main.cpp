// xhmap-calibrate: fits the floor band of the XH-map pipeline to disparity
// files of an empty floor and writes the floor calibration YAML file.
//
// Exit status: 0 written, 1 the frames show no floor, 2 bad arguments or an
// unreadable input file, 3 the output cannot be written, 4 any other error.

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <system_error>
#include <vector>

#include "services/common/disparity_io/disparity_io.h"
#include "services/common/geometry/angles.h"
#include "services/common/program/guarded_main.h"
#include "services/obstacle/xh/floor_calibration.h"
#include "services/obstacle/xh/stage_pictures.h"
#include "services/obstacle/xh/xh_options.h"

namespace {

using xhmap::geometry::RollPitch;
using xhmap::geometry::StereoIntrinsics;
using xhmap::xh::CalibrationOptions;
using xhmap::xh::CalibrationResult;
using xhmap::xh::CalibrationStatus;
using xhmap::xh::FloorCalibrator;

constexpr int kExitNoFloor = 1;
constexpr int kExitUsage = 2;
constexpr int kExitWrite = 3;
constexpr int kExitOtherError = 4;

// The largest --max-width and --max-height [px]: a 16384 x 16384 float frame
// is 1 GiB.
constexpr int kLargestSizeCapPx = 16384;

const char kUsage[] =
    "usage: xhmap-calibrate --focal F --baseline B --output FILE [options] DISPARITY...\n"
    "\n"
    "Fits the floor band v_floor(d) = base + increment (d - reference) +- spread\n"
    "to disparity files of an empty floor (PNG 8/16 bit, PFM, KITTI uint16/256)\n"
    "and writes the floor calibration file the obstacle service loads.\n"
    "\n"
    "  --focal F           focal length [px] (required)\n"
    "  --baseline B        stereo baseline [m] (required)\n"
    "  --cx X, --cy Y      principal point [px] (default: image centre)\n"
    "  --min-disparity D   first disparity level, also the band's reference [px] (2)\n"
    "  --max-disparity D   last disparity level [px] (64)\n"
    "  --level-width W     width of a disparity level [px] (1)\n"
    "  --inlier-threshold R  rows a level peak may lie off the line (3)\n"
    "  --spread-quantile Q   fraction of floor pixels the spread covers (0.99)\n"
    "  --roll R            roll of the camera during calibration [rad] (0)\n"
    "  --pitch P           pitch of the camera during calibration, nose down + [rad] (0)\n"
    "  --format NAME       auto, plain8, plain16, kitti or pfm (auto)\n"
    "  --scale16 S         disparity per count for plain16 (1/256)\n"
    "  --max-width N, --max-height N\n"
    "                      largest frame read [px], 1 to 16384 (8192 x 8192); a\n"
    "                      larger file is refused before it is decoded\n"
    "  --estimate-roll     find the camera's roll relative to the floor in the frames\n"
    "                      (the band is then fitted on the frames levelled by it)\n"
    "  --plot FILE         also write the v-disparity with the fit as a PNG\n"
    "  --quiet             no progress bar\n"
    "  --output FILE       the floor calibration YAML file (required)\n"
    "\n"
    "Exit status: 0 written, 1 the frames show no floor, 2 bad arguments or an\n"
    "unreadable input, 3 the output cannot be written, 4 any other error (out of\n"
    "memory, ...; the message says which).\n";

struct Arguments {
  double focal = NAN;
  double baseline = NAN;
  double cx = NAN;
  double cy = NAN;
  CalibrationOptions calibration;
  RollPitch tilt;
  std::string format = "auto";
  double scale16 = 1.0 / 256.0;
  xhmap::io::ImageSizeLimit size_limit;
  std::string output;
  std::string plot;
  bool quiet = false;
  std::vector<std::string> inputs;
};

// Thrown for a command line that cannot be used.
struct UsageError {
  std::string message;
};

double ParseNumber(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(x)) {
    throw UsageError{flag + " expects a number, got '" + text + "'"};
  }
  return x;
}

// A size cap [px]: the whole of 'text' a decimal integer in [1, kLargestSizeCapPx].
int ParseSizeCap(const std::string& flag, const std::string& text) {
  int x = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, x);
  if (text.empty() || ec != std::errc() || ptr != end || x < 1 || x > kLargestSizeCapPx) {
    throw UsageError{flag + " expects an integer from 1 to " + std::to_string(kLargestSizeCapPx) +
                     ", got '" + text + "'"};
  }
  return x;
}

Arguments Parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError{arg + " needs a value"};
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      throw UsageError{""};
    } else if (arg == "--focal") {
      a.focal = ParseNumber(arg, value());
    } else if (arg == "--baseline") {
      a.baseline = ParseNumber(arg, value());
    } else if (arg == "--cx") {
      a.cx = ParseNumber(arg, value());
    } else if (arg == "--cy") {
      a.cy = ParseNumber(arg, value());
    } else if (arg == "--min-disparity") {
      a.calibration.min_disparity_px = ParseNumber(arg, value());
    } else if (arg == "--max-disparity") {
      a.calibration.max_disparity_px = ParseNumber(arg, value());
    } else if (arg == "--level-width") {
      a.calibration.level_width_px = ParseNumber(arg, value());
    } else if (arg == "--inlier-threshold") {
      a.calibration.inlier_threshold_rows = ParseNumber(arg, value());
    } else if (arg == "--spread-quantile") {
      a.calibration.spread_quantile = ParseNumber(arg, value());
    } else if (arg == "--roll") {
      a.tilt.roll_rad = ParseNumber(arg, value());
    } else if (arg == "--pitch") {
      a.tilt.pitch_rad = ParseNumber(arg, value());
    } else if (arg == "--format") {
      a.format = value();
    } else if (arg == "--scale16") {
      a.scale16 = ParseNumber(arg, value());
    } else if (arg == "--max-width") {
      a.size_limit.max_width_px = ParseSizeCap(arg, value());
    } else if (arg == "--max-height") {
      a.size_limit.max_height_px = ParseSizeCap(arg, value());
    } else if (arg == "--output" || arg == "-o") {
      a.output = value();
    } else if (arg == "--plot") {
      a.plot = value();
    } else if (arg == "--estimate-roll") {
      a.calibration.estimate_roll = true;
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError{"unknown option " + arg};
    } else {
      a.inputs.push_back(arg);
    }
  }
  if (!(a.focal > 0.0)) throw UsageError{"--focal must be given and positive"};
  if (!(a.baseline > 0.0)) throw UsageError{"--baseline must be given and positive"};
  if (a.output.empty()) throw UsageError{"--output must be given"};
  if (a.inputs.empty()) throw UsageError{"no disparity files given"};
  if (!(std::abs(a.tilt.roll_rad) < 1.0 && std::abs(a.tilt.pitch_rad) < 1.0)) {
    throw UsageError{"--roll and --pitch must be below 1 rad"};
  }
  if (!(a.scale16 > 0.0)) throw UsageError{"--scale16 must be positive"};
  try {
    xhmap::xh::ValidateCalibrationOptions(a.calibration);
  } catch (const std::invalid_argument& e) {
    throw UsageError{e.what()};
  }
  return a;
}

void Progress(std::size_t done, std::size_t total) {
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * done / total);
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu frames", filled, "##############################",
               kWidth - filled, "", done, total);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

void PrintFit(const CalibrationResult& r, const Arguments& a) {
  const xhmap::xh::FloorCalibration& c = r.calibration;
  std::printf("floor line:   v = %.3f + %.4f * (d - %.3g) rows\n", c.band.base_row_px,
              c.band.increment_rows_per_px, c.band.reference_disparity_px);
  std::printf("spread:       %.2f rows either side\n", c.band.spread_rows);
  std::printf("levels:       %d of %d level peaks on the line (inlier fraction %.3f)\n",
              c.inlier_levels, c.levels_used, c.inlier_fraction);
  std::printf("rms residual: %.3f rows\n", c.rms_residual_rows);
  std::printf("floor pixels: %.1f%% of the binned pixels lie in the band\n",
              100.0 * c.floor_pixel_fraction);
  std::printf("camera:       implied height increment * B * cos(pitch) = %.3f m\n",
              c.band.increment_rows_per_px * a.baseline * std::cos(a.tilt.pitch_rad));
  std::printf("tilt:         roll %.4f rad, pitch %.4f rad; %d frames of %dx%d\n", c.roll_rad,
              c.pitch_rad, c.frames, c.image_width, c.image_height);
  if (a.calibration.estimate_roll) {
    std::printf("roll:         %.4f rad (%.2f deg) relative to the floor, found in the frames\n",
                c.estimated_roll_rad, xhmap::geometry::DegreesFromRadians(c.estimated_roll_rad));
  }
}

int Main(int argc, char** argv) {
  Arguments args;
  try {
    args = Parse(argc, argv);
  } catch (const UsageError& e) {
    if (e.message.empty()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    std::fprintf(stderr, "xhmap-calibrate: %s\n\n%s", e.message.c_str(), kUsage);
    return kExitUsage;
  }

  xhmap::io::DisparityFormat format;
  try {
    format = xhmap::io::ParseDisparityFormat(args.format);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xhmap-calibrate: --format: %s\n", e.what());
    return kExitUsage;
  }

  FloorCalibrator calibrator(args.calibration);
  cv::Size size;
  try {
    for (std::size_t i = 0; i < args.inputs.size(); ++i) {
      const cv::Mat frame =
          xhmap::io::ReadDisparity(args.inputs[i], format, args.scale16, args.size_limit);
      if (i == 0) size = frame.size();
      if (frame.size() != size) {
        throw std::runtime_error(args.inputs[i] + ": size differs from the first frame's");
      }
      calibrator.AddFrame(frame);
      if (!args.quiet) Progress(i + 1, args.inputs.size());
    }
  } catch (const std::exception& e) {
    if (!args.quiet) std::fputc('\n', stderr);
    std::fprintf(stderr, "xhmap-calibrate: %s\n", e.what());
    return kExitUsage;
  }

  StereoIntrinsics geometry;
  geometry.focal_px = args.focal;
  geometry.baseline_m = args.baseline;
  geometry.cx_px = std::isnan(args.cx) ? 0.5 * (size.width - 1) : args.cx;
  geometry.cy_px = std::isnan(args.cy) ? 0.5 * (size.height - 1) : args.cy;
  const CalibrationResult result = calibrator.Finish(geometry, args.tilt);

  if (!args.plot.empty()) {
    try {
      xhmap::pictures::WritePng(args.plot,
                                xhmap::xh::RenderVDisparity(calibrator.vdisparity(), result));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "xhmap-calibrate: %s\n", e.what());
      return kExitWrite;
    }
  }
  if (result.status != CalibrationStatus::kOk) {
    std::fprintf(stderr, "xhmap-calibrate: the frames show no floor: %s; nothing written\n",
                 result.message.c_str());
    return kExitNoFloor;
  }
  PrintFit(result, args);
  try {
    xhmap::xh::SaveFloorCalibration(args.output, result.calibration);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xhmap-calibrate: %s\n", e.what());
    return kExitWrite;
  }
  std::printf("wrote %s\n", args.output.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-calibrate", kExitOtherError,
                                     [&] { return Main(argc, argv); });
}
