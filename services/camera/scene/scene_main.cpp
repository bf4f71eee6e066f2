// xhmap-scene: renders frames of a synthetic scene to files.
//
//   xhmap-scene SCENE.yaml --out DIR [--frames N] [--rate HZ]
//               [--format pfm|kitti|plain8] [--images]
//
// Writes, for frame i at t = i / rate: disparity_<i>.{pfm,png,pgm},
// label_<i>.png (16-bit, see scene::Label), with --images left_<i>.png and
// right_<i>.png, and ground_truth.csv with one row per obstacle and frame.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_options.h"
#include "services/common/config/dictionary.h"
#include "services/common/disparity_io/disparity_io.h"
#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"

namespace {

constexpr int kMaxFrames = 1000000;

struct Arguments {
  std::string scene_path;
  std::string out_dir;
  int frames = 1;
  double rate_hz = 10.0;
  std::string format_name = "pfm";
  xhmap::io::DisparityFormat format = xhmap::io::DisparityFormat::kPfm;
  std::string extension = ".pfm";
  bool images = false;
};

constexpr char kDescription[] =
    "Renders N frames of a synthetic scene at t = i / HZ into DIR (created if missing):\n"
    "  disparity_NNNNNN.pfm|png|pgm  disparity [px], 0 = no match\n"
    "                                (pfm: float, default; kitti: 16-bit value/256;\n"
    "                                plain8: 8-bit, rounded)\n"
    "  label_NNNNNN.png              16-bit labels: 0 none, 1 floor, 2 + i obstacle i\n"
    "  left_NNNNNN.png, right_NNNNNN.png   textured grey images (with --images)\n"
    "  ground_truth.csv              frame, time, obstacle index, x, y, footprint x, y,\n"
    "                                height, vx, vy (base_link, metres, m/s)";

constexpr char kExitStatuses[] =
    "Exit status: 0 on success, 2 on bad arguments or a bad scene file, 1 when\n"
    "output cannot be written or on any other error (out of memory, ...).";

// Parses the command line into 'a'; returns the exit status when the
// program ends here (after --help or a bad command line).
std::optional<int> Parse(int argc, char** argv, Arguments* a) {
  CLI::App app(kDescription, "xhmap-scene");
  app.footer(kExitStatuses);
  app.add_option("SCENE", a->scene_path, "scene file (YAML, see config/scenes/)")->required();
  app.add_option("--out", a->out_dir, "output folder")->required()->type_name("DIR");
  app.add_option("--frames", a->frames, "frames to render")
      ->check(xhmap::program::IntegerIn(1, kMaxFrames))
      ->capture_default_str();
  app.add_option("--rate", a->rate_hz, "frame rate [Hz]: frame i is at t = i / HZ")
      ->type_name("HZ")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  app.add_option("--format", a->format_name, "disparity file format")
      ->check(CLI::IsMember({"pfm", "kitti", "plain8"}))
      ->capture_default_str();
  app.add_flag("--images", a->images, "also write the left and right images");
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return status;
  if (a->format_name == "kitti") {
    a->format = xhmap::io::DisparityFormat::kKitti16;
    a->extension = ".png";
  } else if (a->format_name == "plain8") {
    a->format = xhmap::io::DisparityFormat::kPlain8;
    a->extension = ".pgm";
  }
  return std::nullopt;
}

std::string FrameName(const std::string& dir, const std::string& stem, int frame,
                      const std::string& extension) {
  char number[16];
  std::snprintf(number, sizeof(number), "%06d", frame);
  return (std::filesystem::path(dir) / (stem + "_" + number + extension)).string();
}

void WriteImage(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot be written");
}

void Run(const Arguments& a, const xhmap::scene::SceneOptions& options) {
  std::filesystem::create_directories(a.out_dir);
  const std::string csv_path = (std::filesystem::path(a.out_dir) / "ground_truth.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw std::runtime_error(csv_path + ": cannot be written");
  csv << "frame,time_s,obstacle,x_m,y_m,footprint_x_m,footprint_y_m,height_m,vx_mps,vy_mps\n";
  csv.precision(9);

  const xhmap::scene::Scene scene(options);
  xhmap::scene::Frame frame;
  for (int i = 0; i < a.frames; ++i) {
    const double t = i / a.rate_hz;
    scene.RenderInto(t, a.images, frame);
    xhmap::io::WriteDisparity(FrameName(a.out_dir, "disparity", i, a.extension), frame.disparity,
                              a.format);
    WriteImage(FrameName(a.out_dir, "label", i, ".png"), frame.label);
    if (a.images) {
      WriteImage(FrameName(a.out_dir, "left", i, ".png"), frame.left);
      WriteImage(FrameName(a.out_dir, "right", i, ".png"), frame.right);
    }
    for (const auto& g : frame.obstacles) {
      csv << i << ',' << t << ',' << g.index << ',' << g.center_m.x() << ',' << g.center_m.y()
          << ',' << g.footprint_m.x() << ',' << g.footprint_m.y() << ',' << g.height_m << ','
          << g.velocity_mps.x() << ',' << g.velocity_mps.y() << '\n';
    }
  }
  if (!csv.flush()) throw std::runtime_error(csv_path + ": write failed");
  std::cout << "xhmap-scene: wrote " << a.frames << " frame(s) of " << scene.obstacle_count()
            << " obstacle(s) to " << a.out_dir << "\n";
}

int Main(int argc, char** argv) {
  Arguments args;
  if (const auto status = Parse(argc, argv, &args)) return *status;
  xhmap::scene::SceneOptions options;
  try {
    options = xhmap::scene::LoadSceneFile(args.scene_path);
  } catch (const xhmap::config::ConfigError& e) {
    std::cerr << "xhmap-scene: bad scene file: " << e.what() << "\n";
    return xhmap::program::kExitUsage;
  }
  Run(args, options);
  return EXIT_SUCCESS;
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-scene", EXIT_FAILURE, [&] { return Main(argc, argv); });
}
