// xhmap-detect: the obstacle pipeline offline, over disparity files or an
// MCAP recording (see detect_command_line.cpp for the command line).

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/common/config/dictionary.h"
#include "services/common/program/command_line.h"
#include "services/common/program/disparity_options.h"
#include "services/common/program/guarded_main.h"
#include "services/common/program/progress.h"
#include "services/obstacle/detect_command_line.h"
#include "services/obstacle/detect_inputs.h"
#include "services/obstacle/detect_recording.h"
#include "services/obstacle/obstacle_options.h"
#include "services/obstacle/offline_detector.h"
#include "services/obstacle/xh/xh_options.h"

namespace {

using xhmap::obstacle::DetectArguments;
using xhmap::obstacle::OfflineDetector;

constexpr char kProgram[] = "xhmap-detect";

// A failure with the exit status it gives.
struct Failure {
  int status;
  std::string message;
};

xhmap::obstacle::ObstacleServiceOptions LoadOptions(const DetectArguments& a) {
  const auto config = xhmap::config::Dictionary::LoadFile(a.config_path);
  // The DDS section is the service's; offline it has no use.
  if (const auto dds = config.GetOptionalDictionary("dds")) dds->MarkAllUsed();
  auto options = xhmap::obstacle::CreateObstacleServiceOptions(
      config.GetDictionary("obstacle"), xhmap::obstacle::DirectoryOf(a.config_path));
  config.CheckAllKeysUsed();
  if (!a.pipeline_path.empty()) options.pipeline = xhmap::xh::LoadPipelineOptions(a.pipeline_path);
  if (!std::isnan(a.cx_px)) options.cx_px = a.cx_px;
  if (!std::isnan(a.cy_px)) options.cy_px = a.cy_px;
  return options;
}

// The camera of a file frame of 'size': a negative principal point
// coordinate is the image centre's.
xhmap::geometry::StereoIntrinsics FileCamera(const DetectArguments& a,
                                             const xhmap::obstacle::ObstacleServiceOptions& o,
                                             const cv::Size& size) {
  xhmap::geometry::StereoIntrinsics g;
  g.focal_px = a.focal_px;
  g.baseline_m = a.baseline_m;
  g.cx_px = o.cx_px < 0.0 ? 0.5 * (size.width - 1) : o.cx_px;
  g.cy_px = o.cy_px < 0.0 ? 0.5 * (size.height - 1) : o.cy_px;
  return g;
}

// Runs every disparity file; returns the exit status.
int RunFiles(const DetectArguments& a, const xhmap::obstacle::ObstacleServiceOptions& options,
             OfflineDetector& detector) {
  xhmap::program::DisparityFileReader reader(a.files);
  auto progress = xhmap::program::Progress::OnStandardError(a.inputs.size(), a.progress_every);
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    cv::Mat frame;
    try {
      frame = reader.Read(a.inputs[i]);
    } catch (const std::exception& e) {
      progress.Finish();
      throw Failure{xhmap::program::kExitUsage, e.what()};
    }
    const double stamp_s = static_cast<double>(i) / a.rate_hz;
    try {
      if (!detector.Process(i, frame, FileCamera(a, options, frame.size()), stamp_s)) {
        progress.Finish();
        std::fprintf(stderr, "%s: %s: frame refused: %s\n", kProgram, a.inputs[i].c_str(),
                     detector.refusal().c_str());
      }
    } catch (const std::runtime_error& e) {
      progress.Finish();
      throw Failure{xhmap::obstacle::kDetectExitWrite, e.what()};
    }
    progress.Update(i + 1);
  }
  progress.Finish();
  return 0;
}

// Runs every disparity frame of the recording, with its IMU samples unless
// the tilt is fixed; returns the exit status.
int RunRecording(const DetectArguments& a, const xhmap::obstacle::ObstacleServiceOptions& options,
                 OfflineDetector& detector) {
  const std::string& path = a.inputs.front();
  auto progress = xhmap::program::Progress::OnStandardError(0, a.progress_every);
  try {
    xhmap::obstacle::RecordingFrames frames(path, options.cx_px, options.cy_px,
                                            options.limits.frame,
                                            xhmap::obstacle::LowestCountedDisparityPx(options));
    cv::Mat view;
    xhmap::geometry::StereoIntrinsics geometry;
    double stamp_s = 0.0;
    std::size_t frame = 0;
    const auto tilt = [&](double s, const xhmap::geometry::RollPitch& t) {
      detector.AddTilt(s, t);
    };
    while (frames.Next(view, geometry, stamp_s, tilt)) {
      try {
        if (!detector.Process(frame, view, geometry, stamp_s)) {
          progress.Finish();
          std::fprintf(stderr, "%s: %s: frame %zu refused: %s\n", kProgram, path.c_str(), frame,
                       detector.refusal().c_str());
        }
      } catch (const std::runtime_error& e) {
        progress.Finish();
        throw Failure{xhmap::obstacle::kDetectExitWrite, e.what()};
      }
      ++frame;
      progress.Update(frame);
    }
    progress.Finish();
    if (frames.truncated()) {
      std::fprintf(stderr,
                   "%s: %s: the recording is cut off (%s); its frames before that were run\n",
                   kProgram, path.c_str(), frames.end_detail().c_str());
    }
    if (frames.bad_total() > 0) {
      std::fprintf(stderr, "%s: %s: %llu recorded samples failed the checks and were skipped\n",
                   kProgram, path.c_str(), static_cast<unsigned long long>(frames.bad_total()));
    }
    if (frame == 0) {
      throw Failure{xhmap::program::kExitUsage,
                    path + ": no disparity frames on /stereo/disparity"};
    }
  } catch (const xhmap::mcap::McapError& e) {
    progress.Finish();
    throw Failure{xhmap::program::kExitUsage, e.what()};
  }
  return 0;
}

int Main(int argc, char** argv) {
  DetectArguments args;
  const std::vector<std::string> words(argv + 1, argv + argc);
  if (const auto status =
          xhmap::obstacle::ParseDetectCommandLine(words, &args, std::cout, std::cerr)) {
    return *status;
  }
  try {
    xhmap::obstacle::ObstacleServiceOptions options;
    try {
      options = LoadOptions(args);
    } catch (const std::exception& e) {
      throw Failure{xhmap::program::kExitUsage, e.what()};
    }
    std::optional<OfflineDetector> detector;
    try {
      detector.emplace(options, args.output_dir, args.format, args.fixed_tilt);
    } catch (const std::invalid_argument& e) {
      throw Failure{xhmap::program::kExitUsage, e.what()};
    } catch (const std::runtime_error& e) {
      throw Failure{xhmap::obstacle::kDetectExitWrite, e.what()};
    }
    const bool recording =
        xhmap::obstacle::KindOfInput(args.inputs.front()) == xhmap::obstacle::InputKind::kMcap;
    const int status =
        recording ? RunRecording(args, options, *detector) : RunFiles(args, options, *detector);
    try {
      detector->Close();
    } catch (const std::runtime_error& e) {
      throw Failure{xhmap::obstacle::kDetectExitWrite, e.what()};
    }
    if (args.summary) std::fputs(FormatSummary(detector->summary()).c_str(), stdout);
    return status;
  } catch (const Failure& f) {
    std::fprintf(stderr, "%s: %s\n", kProgram, f.message.c_str());
    return f.status;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain(kProgram, xhmap::obstacle::kDetectExitOther,
                                     [&] { return Main(argc, argv); });
}
