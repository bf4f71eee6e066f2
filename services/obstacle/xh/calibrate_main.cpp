// xhmap-calibrate: fits the floor band of the XH-map pipeline to disparity
// files of an empty floor and writes the floor calibration YAML file.
//
// Exit status: 0 written, 1 the frames show no floor, 2 bad arguments or an
// unreadable input file, 3 the output cannot be written, 4 any other error.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/common/geometry/angles.h"
#include "services/common/program/command_line.h"
#include "services/common/program/disparity_options.h"
#include "services/common/program/guarded_main.h"
#include "services/common/program/progress.h"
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
constexpr int kExitWrite = 3;
constexpr int kExitOtherError = 4;

// Without a terminal, a progress line every this many frames.
constexpr std::size_t kProgressLineEvery = 10;

constexpr char kDescription[] =
    "Fits the floor band v_floor(d) = base + increment (d - reference) +- spread\n"
    "to disparity files of an empty floor (PNG 8/16 bit, PFM, KITTI uint16/256)\n"
    "and writes the floor calibration file the obstacle service loads.";

constexpr char kExitStatuses[] =
    "Exit status: 0 written, 1 the frames show no floor, 2 bad arguments or an\n"
    "unreadable input, 3 the output cannot be written, 4 any other error (out of\n"
    "memory, ...; the message says which).";

struct Arguments {
  double focal = NAN;
  double baseline = NAN;
  double cx = NAN;
  double cy = NAN;
  CalibrationOptions calibration;
  RollPitch tilt;
  xhmap::program::DisparityFileOptions files;
  std::string output;
  std::string plot;
  bool quiet = false;
  std::vector<std::string> inputs;
};

// Parses the command line into 'a'; returns the exit status when the
// program ends here (after --help or a bad command line).
std::optional<int> Parse(int argc, char** argv, Arguments* a) {
  using xhmap::program::Finite;
  using xhmap::program::Positive;
  CLI::App app(kDescription, "xhmap-calibrate");
  app.footer(kExitStatuses);
  app.add_option("--focal", a->focal, "focal length [px]")->required()->check(Positive());
  app.add_option("--baseline", a->baseline, "stereo baseline [m]")->required()->check(Positive());
  app.add_option("--cx", a->cx, "principal point column [px] (default: image centre)")
      ->check(Finite());
  app.add_option("--cy", a->cy, "principal point row [px] (default: image centre)")
      ->check(Finite());
  app.add_option("--min-disparity", a->calibration.min_disparity_px,
                 "first disparity level, also the band's reference [px]")
      ->check(Finite())
      ->capture_default_str();
  app.add_option("--max-disparity", a->calibration.max_disparity_px, "last disparity level [px]")
      ->check(Finite())
      ->capture_default_str();
  app.add_option("--level-width", a->calibration.level_width_px, "width of a disparity level [px]")
      ->check(Finite())
      ->capture_default_str();
  app.add_option("--inlier-threshold", a->calibration.inlier_threshold_rows,
                 "rows a level peak may lie off the line")
      ->check(Finite())
      ->capture_default_str();
  app.add_option("--spread-quantile", a->calibration.spread_quantile,
                 "fraction of floor pixels the spread covers")
      ->check(Finite())
      ->capture_default_str();
  app.add_option("--roll", a->tilt.roll_rad,
                 "roll of the camera during calibration [rad], below 1 in magnitude (0)")
      ->check(Finite());
  app.add_option("--pitch", a->tilt.pitch_rad,
                 "pitch of the camera during calibration, nose down + [rad], below 1 in "
                 "magnitude (0)")
      ->check(Finite());
  xhmap::program::AddDisparityFileOptions(app, &a->files);
  app.add_flag("--estimate-roll", a->calibration.estimate_roll,
               "find the camera's roll relative to the floor in the frames (the band is then "
               "fitted on the frames levelled by it)");
  app.add_option("--plot", a->plot, "also write the v-disparity with the fit as a PNG")
      ->type_name("FILE");
  app.add_flag("--quiet", a->quiet, "no progress bar");
  app.add_option("-o,--output", a->output, "the floor calibration YAML file")
      ->required()
      ->type_name("FILE");
  app.add_option("DISPARITY", a->inputs, "disparity files of an empty floor")->required();
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return status;
  try {
    if (!(std::abs(a->tilt.roll_rad) < 1.0 && std::abs(a->tilt.pitch_rad) < 1.0)) {
      throw std::invalid_argument("--roll and --pitch must be below 1 rad");
    }
    xhmap::xh::ValidateCalibrationOptions(a->calibration);
  } catch (const std::invalid_argument& e) {
    return xhmap::program::RefuseCommandLine(app, e.what());
  }
  return std::nullopt;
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
  if (const auto status = Parse(argc, argv, &args)) return *status;
  FloorCalibrator calibrator(args.calibration);
  xhmap::program::DisparityFileReader reader(args.files);
  std::optional<xhmap::program::Progress> progress;
  if (!args.quiet) {
    progress = xhmap::program::Progress::OnStandardError(args.inputs.size(), kProgressLineEvery);
  }
  try {
    for (std::size_t i = 0; i < args.inputs.size(); ++i) {
      calibrator.AddFrame(reader.Read(args.inputs[i]));
      if (progress) progress->Update(i + 1);
    }
  } catch (const std::exception& e) {
    if (progress) progress->Finish();
    std::fprintf(stderr, "xhmap-calibrate: %s\n", e.what());
    return xhmap::program::kExitUsage;
  }
  const cv::Size size = reader.size();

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
