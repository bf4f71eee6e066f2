// xhmap-scene: renders frames of a synthetic scene to files.
//
//   xhmap-scene SCENE.yaml --out DIR [--frames N] [--rate HZ]
//               [--format pfm|kitti|plain8] [--images]
//
// Writes, for frame i at t = i / rate: disparity_<i>.{pfm,png,pgm},
// label_<i>.png (16-bit, see scene::Label), with --images left_<i>.png and
// right_<i>.png, and ground_truth.csv with one row per obstacle and frame.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_options.h"
#include "services/common/config/dictionary.h"
#include "services/common/disparity_io/disparity_io.h"
#include "services/common/program/guarded_main.h"

namespace {

constexpr int kBadArguments = 2;
constexpr int kMaxFrames = 1000000;

struct Arguments {
  std::string scene_path;
  std::string out_dir;
  int frames = 1;
  double rate_hz = 10.0;
  xhmap::io::DisparityFormat format = xhmap::io::DisparityFormat::kPfm;
  std::string extension = ".pfm";
  bool images = false;
  bool help = false;
};

void PrintUsage(std::ostream& out) {
  out << "Usage: xhmap-scene SCENE.yaml --out DIR [--frames N] [--rate HZ]\n"
         "                   [--format pfm|kitti|plain8] [--images]\n"
         "\n"
         "Renders N frames (default 1) of a synthetic scene at t = i / HZ\n"
         "(default 10 Hz) into DIR (created if missing):\n"
         "  disparity_NNNNNN.pfm|png|pgm  disparity [px], 0 = no match\n"
         "                                (pfm: float, default; kitti: 16-bit value/256;\n"
         "                                plain8: 8-bit, rounded)\n"
         "  label_NNNNNN.png              16-bit labels: 0 none, 1 floor, 2 + i obstacle i\n"
         "  left_NNNNNN.png, right_NNNNNN.png   textured grey images (with --images)\n"
         "  ground_truth.csv              frame, time, obstacle index, x, y, footprint x, y,\n"
         "                                height, vx, vy (base_link, metres, m/s)\n"
         "Exit status: 0 on success, 2 on bad arguments or a bad scene file, 1 when\n"
         "output cannot be written or on any other error (out of memory, ...).\n";
}

std::string NeedValue(int argc, char** argv, int& i) {
  const std::string flag = argv[i];
  if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
  return argv[++i];
}

int ParseInt(const std::string& flag, const std::string& text, int lo, int hi) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || value < lo || value > hi) {
    throw std::invalid_argument(flag + ": got '" + text + "', expected an integer in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(value);
}

double ParsePositive(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(flag + ": got '" + text + "', expected a positive number");
  }
  return value;
}

Arguments Parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      a.help = true;
      return a;
    } else if (arg == "--out") {
      a.out_dir = NeedValue(argc, argv, i);
    } else if (arg == "--frames") {
      a.frames = ParseInt(arg, NeedValue(argc, argv, i), 1, kMaxFrames);
    } else if (arg == "--rate") {
      a.rate_hz = ParsePositive(arg, NeedValue(argc, argv, i));
    } else if (arg == "--format") {
      const std::string name = NeedValue(argc, argv, i);
      if (name == "pfm") {
        a.format = xhmap::io::DisparityFormat::kPfm;
        a.extension = ".pfm";
      } else if (name == "kitti") {
        a.format = xhmap::io::DisparityFormat::kKitti16;
        a.extension = ".png";
      } else if (name == "plain8") {
        a.format = xhmap::io::DisparityFormat::kPlain8;
        a.extension = ".pgm";
      } else {
        throw std::invalid_argument("--format: got '" + name + "', expected pfm, kitti or plain8");
      }
    } else if (arg == "--images") {
      a.images = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw std::invalid_argument("unknown option " + arg);
    } else if (a.scene_path.empty()) {
      a.scene_path = arg;
    } else {
      throw std::invalid_argument("unexpected argument '" + arg + "' (one scene file only)");
    }
  }
  if (a.scene_path.empty()) throw std::invalid_argument("missing the scene file");
  if (a.out_dir.empty()) throw std::invalid_argument("missing --out DIR");
  return a;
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
  try {
    args = Parse(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << "xhmap-scene: " << e.what() << "\n\n";
    PrintUsage(std::cerr);
    return kBadArguments;
  }
  if (args.help) {
    PrintUsage(std::cout);
    return EXIT_SUCCESS;
  }
  xhmap::scene::SceneOptions options;
  try {
    options = xhmap::scene::LoadSceneFile(args.scene_path);
  } catch (const xhmap::config::ConfigError& e) {
    std::cerr << "xhmap-scene: bad scene file: " << e.what() << "\n";
    return kBadArguments;
  }
  Run(args, options);
  return EXIT_SUCCESS;
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-scene", EXIT_FAILURE, [&] { return Main(argc, argv); });
}
