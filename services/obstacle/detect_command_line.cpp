#include "services/obstacle/detect_command_line.h"

#include <map>
#include <stdexcept>

#include "services/common/program/command_line.h"
#include "services/obstacle/detect_inputs.h"

namespace xhmap::obstacle {

namespace {

constexpr char kDescription[] =
    "Runs the obstacle service's pipeline (roll compensation, floor removal, XH-map,\n"
    "occupancy grid, obstacle extraction, UKF tracker) offline over disparity files\n"
    "(PNG 8/16 bit, PFM, KITTI uint16/256; folders of them in natural order) or one\n"
    "MCAP recording of xhmap-record (rt/stereo/disparity, with rt/tilt/imu when\n"
    "recorded). Writes per frame into the output folder frame_NNNNNN_grid.png,\n"
    "frame_NNNNNN_xhmap.png, frame_NNNNNN_floor.png (the disparity with the\n"
    "removed floor) and frame_NNNNNN_cells.pgm (the grid's cells, one byte each as\n"
    "nav_msgs/OccupancyGrid holds them, unknown = 255), and one row per detection\n"
    "and confirmed track to obstacles.csv or obstacles.jsonl.";

constexpr char kFooter[] =
    "Tilt: the MCAP's IMU samples, else --roll/--pitch, else the floor\n"
    "calibration's. Exit status: 0 done, 2 bad arguments, configuration or input\n"
    "file (the message names it), 3 the output cannot be written, 4 any other error.";

// Tilt angles must stay below this in magnitude [rad], as for
// xhmap-calibrate.
constexpr double kMaxTiltRad = 1.0;

}  // namespace

std::optional<int> ParseDetectCommandLine(const std::vector<std::string>& args, DetectArguments* a,
                                          std::ostream& out, std::ostream& err) {
  using program::Finite;
  using program::Positive;
  CLI::App app(kDescription, "xhmap-detect");
  app.footer(kFooter);
  double roll = NAN;
  double pitch = NAN;
  app.add_option("--config", a->config_path, "obstacle service configuration")
      ->type_name("FILE")
      ->capture_default_str();
  app.add_option("--pipeline", a->pipeline_path,
                 "pipeline file to use instead of the configuration's pipeline_file")
      ->type_name("FILE");
  app.add_option("-o,--output", a->output_dir, "folder the pictures and rows are written to")
      ->required()
      ->type_name("DIR");
  app.add_flag("--summary", a->summary,
               "print counts (frames, frames with obstacles, obstacles, tracks born) and the "
               "time per frame");
  program::AddChoiceOption(
      app, "--format",
      std::map<std::string, RowFormat>{{"csv", RowFormat::kCsv}, {"json", RowFormat::kJson}},
      &a->format, "rows as csv or json (JSON lines)");
  app.add_option("--focal", a->focal_px, "focal length of disparity files [px]")->check(Positive());
  app.add_option("--baseline", a->baseline_m, "stereo baseline of disparity files [m]")
      ->check(Positive());
  app.add_option("--cx", a->cx_px,
                 "principal point column [px] (default: configuration, else "
                 "the image centre)")
      ->check(Finite());
  app.add_option("--cy", a->cy_px,
                 "principal point row [px] (default: configuration, else the "
                 "image centre)")
      ->check(Finite());
  app.add_option("--roll", roll, "fixed roll of every frame [rad], below 1 in magnitude")
      ->check(Finite());
  app.add_option("--pitch", pitch,
                 "fixed pitch of every frame, nose down + [rad], below 1 in magnitude")
      ->check(Finite());
  app.add_option("--rate", a->rate_hz, "frame rate of disparity files [Hz]: their time stamps")
      ->check(Positive())
      ->capture_default_str();
  app.add_option("--progress-every", a->progress_every,
                 "without a terminal, a progress line every N frames")
      ->type_name("N")
      ->check(program::AtLeast(1))
      ->capture_default_str();
  program::AddDisparityFileOptions(app, &a->files, "--disparity-format");
  app.add_option("INPUT", a->inputs, "disparity files, folders of them, or one .mcap file")
      ->required();
  if (const auto status = program::ParseArguments(app, args, out, err)) return status;
  try {
    if (a->output_dir.empty()) throw std::invalid_argument("--output: must not be empty");
    if (!std::isnan(roll) || !std::isnan(pitch)) {
      geometry::RollPitch tilt{std::isnan(roll) ? 0.0 : roll, std::isnan(pitch) ? 0.0 : pitch};
      if (!(std::abs(tilt.roll_rad) < kMaxTiltRad && std::abs(tilt.pitch_rad) < kMaxTiltRad)) {
        throw std::invalid_argument("--roll and --pitch must be below 1 rad");
      }
      a->fixed_tilt = tilt;
    }
    a->inputs = ExpandInputs(a->inputs);
    const bool files = KindOfInput(a->inputs.front()) == InputKind::kDisparityFile;
    if (files && (std::isnan(a->focal_px) || std::isnan(a->baseline_m))) {
      throw std::invalid_argument("--focal and --baseline are needed for disparity files");
    }
  } catch (const std::invalid_argument& e) {
    return program::RefuseCommandLine(app, e.what(), err);
  }
  return std::nullopt;
}

}  // namespace xhmap::obstacle
