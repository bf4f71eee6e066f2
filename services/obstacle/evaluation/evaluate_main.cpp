// xhmap-evaluate: scores the obstacle grid of matched disparities against
// LiDAR ground truth, frame by frame (see docs/evaluation.md).

#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "services/common/disparity_io/disparity_io.h"
#include "services/common/program/command_line.h"
#include "services/common/program/failure.h"
#include "services/common/program/guarded_main.h"
#include "services/obstacle/evaluation/evaluation_options.h"
#include "services/obstacle/evaluation/frame_evaluation.h"
#include "services/obstacle/evaluation/overlay_picture.h"
#include "services/obstacle/xh/xh_options.h"

namespace {

constexpr char kProgram[] = "xhmap-evaluate";
constexpr int kExitWrite = 3;
constexpr int kExitOther = 4;

constexpr char kDescription[] =
    "Runs the obstacle pipeline on each matched disparity and on its LiDAR disparity, and\n"
    "scores both grids against the LiDAR points standing on the fitted road plane: per\n"
    "range bin, precision (occupied cells the LiDAR supports) and recall (LiDAR obstacle\n"
    "cells marked occupied).";
constexpr char kExitStatuses[] =
    "Exit status: 0 done, 2 bad arguments, configuration or input file, 3 a picture\n"
    "cannot be written, 4 anything else.";

struct Arguments {
  std::string pipeline_path = "config/kitti/pipeline.yaml";
  std::string evaluation_path = "config/kitti/evaluation.yaml";
  std::string output_dir;
  std::vector<std::string> inputs;  // matched, LiDAR, matched, LiDAR, ...
};

using xhmap::program::Failure;

std::string FrameName(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

cv::Mat Read(const std::string& path) {
  try {
    return xhmap::io::ReadDisparity(path);
  } catch (const std::exception& e) {
    throw Failure{xhmap::program::kExitUsage, e.what()};
  }
}

int Main(int argc, char** argv) {
  Arguments a;
  CLI::App app(kDescription, kProgram);
  app.footer(kExitStatuses);
  app.add_option("--pipeline", a.pipeline_path, "obstacle pipeline options")->capture_default_str();
  app.add_option("--evaluation", a.evaluation_path, "camera and scoring options")
      ->capture_default_str();
  app.add_option("-o,--output", a.output_dir,
                 "folder for one overlay PNG per frame (reference red, grid green, both yellow)");
  app.add_option("PAIRS", a.inputs,
                 "matched disparity (PFM, PNG, PGM) and LiDAR disparity (KITTI 16-bit PNG), "
                 "pair after pair")
      ->required();
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  if (a.inputs.size() % 2 != 0) {
    return xhmap::program::RefuseCommandLine(
        app, "PAIRS: give a LiDAR disparity after each matched disparity (got " +
                 std::to_string(a.inputs.size()) + " files)");
  }
  return xhmap::program::ReportingFailures(kProgram, [&] {
    xhmap::xh::PipelineOptions pipeline;
    xhmap::evaluation::EvaluationOptions options;
    try {
      pipeline = xhmap::xh::LoadPipelineOptions(a.pipeline_path);
      options = xhmap::evaluation::LoadEvaluationOptions(a.evaluation_path);
    } catch (const std::exception& e) {
      throw Failure{xhmap::program::kExitUsage, e.what()};
    }
    if (!a.output_dir.empty()) {
      std::error_code error;
      std::filesystem::create_directories(a.output_dir, error);
      if (error) throw Failure{kExitWrite, a.output_dir + ": " + error.message()};
    }
    for (std::size_t i = 0; i < a.inputs.size(); i += 2) {
      const cv::Mat matched = Read(a.inputs[i]);
      const cv::Mat lidar = Read(a.inputs[i + 1]);
      const std::string frame = FrameName(a.inputs[i]);
      xhmap::evaluation::FrameEvaluation e;
      try {
        e = xhmap::evaluation::EvaluateFrame(matched, lidar, pipeline, options);
      } catch (const std::invalid_argument& error) {
        throw Failure{xhmap::program::kExitUsage,
                      a.inputs[i] + ", " + a.inputs[i + 1] + ": " + error.what()};
      }
      std::fputs(xhmap::evaluation::FormatScores(frame, e).c_str(), stdout);
      if (a.output_dir.empty()) continue;
      const std::string png = a.output_dir + "/" + frame + "_overlay.png";
      const cv::Mat picture =
          xhmap::evaluation::RenderOverlay(e.matched_grid, e.reference, options.range_edges_m);
      bool written = false;
      try {
        written = cv::imwrite(png, picture);
      } catch (const cv::Exception&) {
      }
      if (!written) throw Failure{kExitWrite, png + ": cannot be written"};
    }
    return 0;
  });
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain(kProgram, kExitOther, [&] { return Main(argc, argv); });
}
