// Runs the xhmap-camera program: the default (scene) configuration must not
// load the media module nor OpenCV's imgcodecs and videoio; a file source
// must work through the module; a missing or broken module must stop the
// program with status 2 and the reason. DDS stays on this machine (localhost
// profile, ROS_LOCALHOST_ONLY=1, a random domain).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/testing/temp_dir.h"

extern char** environ;

namespace xhmap::camera {
namespace {

// Longest wait for an expected line before the test gives up; not a
// performance bound.
constexpr auto kPatience = std::chrono::seconds(30);

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One run of a program with stdout and stderr in a log file.
class Program {
 public:
  Program(const std::string& program, const std::vector<std::string>& args,
          const std::filesystem::path& log)
      : log_(log) {
    std::vector<std::string> env{"ROS_LOCALHOST_ONLY=1"};
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string entry = *e;
      if (entry.rfind("ROS_LOCALHOST_ONLY=", 0) != 0 && entry.rfind("ROS_DOMAIN_ID=", 0) != 0) {
        env.push_back(entry);
      }
    }
    std::vector<std::string> argv{program};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> argv_c, env_c;
    for (auto& a : argv) argv_c.push_back(a.data());
    argv_c.push_back(nullptr);
    for (auto& e : env) env_c.push_back(e.data());
    env_c.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int error =
        posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv_c.data(), env_c.data());
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) pid_ = -1;
  }
  ~Program() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  bool started() const { return pid_ > 0; }

  // Waits until the output holds 'text' (true) or the program has ended
  // without it (false).
  bool WaitForOutput(const std::string& text) {
    const auto deadline = std::chrono::steady_clock::now() + kPatience;
    while (std::chrono::steady_clock::now() < deadline) {
      if (Output().find(text) != std::string::npos) return true;
      if (Ended()) return Output().find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }

  // The process's memory map (/proc/<pid>/maps), read while it runs.
  std::string Maps() const { return ReadFile("/proc/" + std::to_string(pid_) + "/maps"); }

  // Sends SIGTERM (unless 'terminate' is false) and returns the exit status,
  // or -1 when it did not exit normally in time.
  int Finish(bool terminate) {
    if (terminate && !Ended()) kill(pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + kPatience;
    while (!Ended() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return Ended() && WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }

  std::string Output() const { return ReadFile(log_); }

 private:
  bool Ended() {
    if (ended_) return true;
    if (waitpid(pid_, &status_, WNOHANG) == pid_) {
      ended_ = true;
      pid_ = -1;
    }
    return ended_;
  }

  std::filesystem::path log_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool ended_ = false;
};

int RandomDomain() {
  std::random_device seed;
  return 150 + static_cast<int>(seed() % 80);
}

// The service arguments for 'config' on a fresh domain.
std::vector<std::string> ServiceArgs(const std::string& config) {
  return {"--config",   config,
          "--profiles", XHMAP_QOS_PROFILES_FILE,
          "--domain",   std::to_string(RandomDomain())};
}

bool Maps(const std::string& maps, const std::string& library) {
  return maps.find(library) != std::string::npos;
}

class CameraMainTest : public ::testing::Test {
 protected:
  // Three 64x48 textured pairs (right = left shifted by 4 px) and a service
  // file reading them once at 'rate_hz'.
  std::string WriteFilesConfig(double rate_hz) const {
    for (int i = 0; i < 3; ++i) {
      const cv::Mat left = stereo::testing::RandomImage(cv::Size(64, 48), 7 + i);
      cv::Mat right = cv::Mat::zeros(left.size(), CV_8UC1);
      left(cv::Rect(4, 0, 60, 48)).copyTo(right(cv::Rect(0, 0, 60, 48)));
      cv::imwrite(dir_.File("left_" + std::to_string(i) + ".png"), left);
      cv::imwrite(dir_.File("right_" + std::to_string(i) + ".png"), right);
    }
    const std::string config = dir_.File("camera_files.yaml");
    std::ofstream(config) << "dds: {transport: localhost}\n"
                             "camera:\n"
                             "  rate_hz: "
                          << rate_hz
                          << "\n"
                             "  loop: false\n"
                             "  source:\n"
                             "    type: files\n"
                             "    files: {left_pattern: left_%d.png, right_pattern: right_%d.png}\n"
                             "  camera: {focal_px: 100.0, baseline_m: 0.1, cx_px: 31.5, cy_px: "
                             "23.5, width: 64, height: 48}\n"
                             "  matcher: {num_disparities: 16, block_size: 5}\n";
    return config;
  }

  // A copy of xhmap-camera in a folder of its own, without the module.
  std::string CopyProgram() const {
    const std::filesystem::path folder = dir_.path() / "bin";
    std::filesystem::create_directories(folder);
    const std::filesystem::path copy = folder / "xhmap-camera";
    std::filesystem::copy_file(XHMAP_CAMERA_CLI, copy);
    return copy.string();
  }

  std::filesystem::path Log(const std::string& name) const { return dir_.path() / (name + ".log"); }

  xhmap::testing::TempDir dir_{"camera_main"};
};

TEST_F(CameraMainTest, DefaultConfigurationLoadsNoMediaLibraries) {
  Program camera(XHMAP_CAMERA_CLI, ServiceArgs(std::string(XHMAP_CONFIG_DIR) + "/camera.yaml"),
                 Log("scene"));
  ASSERT_TRUE(camera.started());
  // Printed once the source is open and the DDS entities exist.
  ASSERT_TRUE(camera.WaitForOutput("xhmap-camera: synthetic scene")) << camera.Output();
  const std::string maps = camera.Maps();
  EXPECT_TRUE(Maps(maps, "libopencv_core")) << "the map should list the program's libraries";
  EXPECT_TRUE(Maps(maps, "libopencv_calib3d"));
  for (const char* library : {"xhmap_camera_media", "libopencv_imgcodecs", "libopencv_videoio",
                              "libavcodec", "libgdal"}) {
    EXPECT_FALSE(Maps(maps, library)) << library << " is loaded by the scene configuration";
  }
  EXPECT_EQ(camera.Finish(true), 0) << camera.Output();
  EXPECT_NE(camera.Output().find("stopped after"), std::string::npos) << camera.Output();
}

TEST_F(CameraMainTest, FileSourceRunsThroughTheModule) {
  // 1 Hz: three frames take over two seconds, time to read the map.
  Program camera(XHMAP_CAMERA_CLI, ServiceArgs(WriteFilesConfig(1.0)), Log("files"));
  ASSERT_TRUE(camera.started());
  ASSERT_TRUE(camera.WaitForOutput("xhmap-camera: image pairs")) << camera.Output();
  const std::string maps = camera.Maps();
  EXPECT_TRUE(Maps(maps, "xhmap_camera_media"));
  EXPECT_TRUE(Maps(maps, "libopencv_imgcodecs"));
  EXPECT_EQ(camera.Finish(false), 0) << camera.Output();
  EXPECT_NE(camera.Output().find("source finished after 3 published frames"), std::string::npos)
      << camera.Output();
}

TEST_F(CameraMainTest, MissingModuleExitsTwoWithTheReason) {
  Program camera(CopyProgram(), ServiceArgs(WriteFilesConfig(15.0)), Log("missing"));
  ASSERT_TRUE(camera.started());
  EXPECT_EQ(camera.Finish(false), 2) << camera.Output();
  const std::string output = camera.Output();
  EXPECT_NE(output.find("need the media module xhmap_camera_media"), std::string::npos) << output;
  EXPECT_NE(output.find((dir_.path() / "bin" / "xhmap_camera_media").string()), std::string::npos)
      << output;
}

TEST_F(CameraMainTest, BrokenModuleExitsTwoWithTheReason) {
  const std::string program = CopyProgram();
  const std::filesystem::path module = std::filesystem::path(program).parent_path() /
                                       std::filesystem::path(XHMAP_CAMERA_MEDIA_MODULE).filename();
  std::ofstream(module) << "not a shared object\n";
  Program camera(program, ServiceArgs(WriteFilesConfig(15.0)), Log("broken"));
  ASSERT_TRUE(camera.started());
  EXPECT_EQ(camera.Finish(false), 2) << camera.Output();
  EXPECT_NE(camera.Output().find("cannot load the media module " + module.string()),
            std::string::npos)
      << camera.Output();
}

}  // namespace
}  // namespace xhmap::camera
