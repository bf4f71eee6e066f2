// xhmap-match: matches rectified stereo pairs with the camera's configured
// matcher and writes each disparity as a PFM file (the camera service's
// matching, offline, for xhmap-evaluate and other tools).

#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "services/camera/stereo/camera_options.h"
#include "services/camera/stereo/stereo_matcher.h"
#include "services/common/config/dictionary.h"
#include "services/common/disparity_io/disparity_io.h"
#include "services/common/program/command_line.h"
#include "services/common/program/failure.h"
#include "services/common/program/guarded_main.h"

namespace {

constexpr char kProgram[] = "xhmap-match";
constexpr int kExitWrite = 3;
constexpr int kExitOther = 4;

constexpr char kDescription[] =
    "Matches rectified grey stereo pairs with the matcher of a camera configuration (a\n"
    "camera service file such as config/kitti/camera.yaml: its camera section's matcher;\n"
    "the source, DDS and mounting sections are not used) and writes <left>.pfm per pair,\n"
    "<left> being the left file's name without its extension and a trailing \"_left\".";
constexpr char kExitStatuses[] =
    "Exit status: 0 done, 2 bad arguments, configuration or image, 3 output cannot be\n"
    "written, 4 anything else.";

using xhmap::program::Failure;

// The matcher of the camera section; the service's other sections are
// accepted as they are.
xhmap::stereo::MatcherOptions LoadMatcher(const std::string& path) {
  const auto config = xhmap::config::Dictionary::LoadFile(path);
  for (const char* section : {"dds", "frames", "mounting"}) {
    if (const auto d = config.GetOptionalDictionary(section)) d->MarkAllUsed();
  }
  config.GetBool("publish_left_image", false);
  const xhmap::config::Dictionary camera = config.GetDictionary("camera");
  const xhmap::stereo::CameraOptions options = xhmap::stereo::CreateCameraOptions(camera);
  config.CheckAllKeysUsed();
  if (options.pipeline.calibration) {
    throw xhmap::config::ConfigError(
        path + ": camera.calibration: xhmap-match takes rectified pairs; give camera instead");
  }
  return options.pipeline.matcher;
}

cv::Mat ReadGrey(const std::string& path) {
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
  }
  if (image.empty()) throw Failure{xhmap::program::kExitUsage, path + ": cannot read the image"};
  return image;
}

std::string OutputName(const std::string& left) {
  std::string stem = std::filesystem::path(left).stem().string();
  const std::string suffix = "_left";
  if (stem.size() > suffix.size() &&
      stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0) {
    stem.resize(stem.size() - suffix.size());
  }
  return stem + ".pfm";
}

int Main(int argc, char** argv) {
  std::string config_path = "config/kitti/camera.yaml";
  std::string output_dir = ".";
  std::vector<std::string> inputs;
  CLI::App app(kDescription, kProgram);
  app.footer(kExitStatuses);
  app.add_option("-c,--config", config_path, "camera service configuration")->capture_default_str();
  app.add_option("-o,--output", output_dir, "folder for the PFM files")->capture_default_str();
  app.add_option("PAIRS", inputs, "left and right image, pair after pair")->required();
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  if (inputs.size() % 2 != 0) {
    return xhmap::program::RefuseCommandLine(
        app, "PAIRS: give a right image after each left image (got " +
                 std::to_string(inputs.size()) + " files)");
  }
  return xhmap::program::ReportingFailures(kProgram, [&] {
    xhmap::stereo::MatcherOptions matcher_options;
    try {
      matcher_options = LoadMatcher(config_path);
    } catch (const std::exception& e) {
      throw Failure{xhmap::program::kExitUsage, e.what()};
    }
    std::error_code error;
    std::filesystem::create_directories(output_dir, error);
    if (error) throw Failure{kExitWrite, output_dir + ": " + error.message()};
    xhmap::stereo::StereoMatcher matcher(matcher_options);
    cv::Mat disparity;
    for (std::size_t i = 0; i < inputs.size(); i += 2) {
      const cv::Mat left = ReadGrey(inputs[i]);
      const cv::Mat right = ReadGrey(inputs[i + 1]);
      try {
        matcher.Compute(left, right, &disparity);
      } catch (const std::invalid_argument& e) {
        throw Failure{xhmap::program::kExitUsage,
                      inputs[i] + ", " + inputs[i + 1] + ": " + e.what()};
      }
      const std::string out = output_dir + "/" + OutputName(inputs[i]);
      try {
        xhmap::io::WriteDisparity(out, disparity, xhmap::io::DisparityFormat::kPfm);
      } catch (const xhmap::io::DisparityIoError& e) {
        throw Failure{kExitWrite, e.what()};
      }
      std::printf("%s\n", out.c_str());
    }
    return 0;
  });
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain(kProgram, kExitOther, [&] { return Main(argc, argv); });
}
