// Runs the xhmap-scene program and checks its exit status and output files.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_options.h"
#include "services/common/disparity_io/disparity_io.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::scene {
namespace {

class SceneCliTest : public ::testing::Test {
 protected:
  // Exit status of the program run with 'args'; output goes to a log file.
  int Run(const std::string& args) const {
    std::filesystem::create_directories(log_dir());
    const std::string command = std::string(XHMAP_SCENE_CLI) + " " + args + " > " +
                                (log_dir() / "out.txt").string() + " 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::string Output() const {
    std::ifstream in(log_dir() / "out.txt");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::filesystem::path log_dir() const { return root_.path() / "log"; }
  std::string Demo() const { return std::string(XHMAP_SCENES_DIR) + "/demo.yaml"; }

  // The program writes into dir_, which does not exist before it runs.
  xhmap::testing::TempDir root_{"scene_cli"};
  std::filesystem::path dir_ = root_.path() / "out";
};

TEST_F(SceneCliTest, HelpSucceeds) {
  EXPECT_EQ(Run("--help"), 0);
  EXPECT_NE(Output().find("Usage: xhmap-scene"), std::string::npos) << Output();
}

TEST_F(SceneCliTest, BadArgumentsExitTwoWithAMessage) {
  EXPECT_EQ(Run(""), 2);
  EXPECT_NE(Output().find("SCENE is required"), std::string::npos) << Output();
  EXPECT_EQ(Run(Demo()), 2);
  EXPECT_NE(Output().find("--out"), std::string::npos) << Output();
  EXPECT_EQ(Run(Demo() + " --out " + dir_.string() + " --format tiff"), 2);
  EXPECT_NE(Output().find("tiff"), std::string::npos) << Output();
  EXPECT_EQ(Run(Demo() + " --out " + dir_.string() + " --frames 0"), 2);
  EXPECT_EQ(Run(Demo() + " --out " + dir_.string() + " --frames x"), 2);
  EXPECT_EQ(Run(Demo() + " --out " + dir_.string() + " --rate -3"), 2);
  EXPECT_EQ(Run(Demo() + " --out " + dir_.string() + " --colour"), 2);
  EXPECT_EQ(Run(Demo() + " --out"), 2);
  EXPECT_FALSE(std::filesystem::exists(dir_));
}

TEST_F(SceneCliTest, BadSceneFileExitsTwoNamingTheKey) {
  std::filesystem::create_directories(log_dir());
  const std::string bad = (log_dir() / "bad.yaml").string();
  {
    std::ofstream out(bad);
    out << "camera: {focal_px: 486, baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: 640, "
           "height: 480}\nmounting: {height_m: 0.6, rol_deg: 3}\n";
  }
  EXPECT_EQ(Run(bad + " --out " + dir_.string()), 2);
  EXPECT_NE(Output().find("mounting.rol_deg"), std::string::npos) << Output();
  EXPECT_EQ(Run((log_dir() / "missing.yaml").string() + " --out " + dir_.string()), 2);
  EXPECT_NE(Output().find("missing.yaml"), std::string::npos) << Output();
}

TEST_F(SceneCliTest, WritesFramesImagesLabelsAndGroundTruth) {
  ASSERT_EQ(Run(Demo() + " --out " + dir_.string() + " --frames 3 --rate 5 --images"), 0)
      << Output();
  const Scene scene(LoadSceneFile(Demo()));
  for (int i = 0; i < 3; ++i) {
    const std::string n = "00000" + std::to_string(i);
    const Frame expected = scene.Render(i / 5.0, true);
    const cv::Mat d = io::ReadDisparity((dir_ / ("disparity_" + n + ".pfm")).string());
    EXPECT_EQ(cv::norm(d, expected.disparity, cv::NORM_INF), 0.0) << "frame " << i;
    const cv::Mat label =
        cv::imread((dir_ / ("label_" + n + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(label.type(), CV_16UC1);
    EXPECT_EQ(cv::countNonZero(label != expected.label), 0);
    const cv::Mat left = cv::imread((dir_ / ("left_" + n + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(left.type(), CV_8UC1);
    EXPECT_EQ(cv::norm(left, expected.left, cv::NORM_INF), 0.0);
    EXPECT_TRUE(std::filesystem::exists(dir_ / ("right_" + n + ".png")));
  }
  std::ifstream csv(dir_ / "ground_truth.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "frame,time_s,obstacle,x_m,y_m,footprint_x_m,footprint_y_m,height_m,vx_mps,vy_mps");
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  const std::size_t obstacles = static_cast<std::size_t>(scene.obstacle_count());
  ASSERT_EQ(rows.size(), 3 * obstacles);
  // Frame 2, t = 0.4 s: the second box moves at 0.1 m/s along y.
  const GroundTruthObstacle g = scene.Render(0.4).obstacles[1];
  std::stringstream expected;
  expected.precision(9);
  expected << 2 << ',' << 0.4 << ',' << 1 << ',' << g.center_m.x() << ',' << g.center_m.y() << ','
           << g.footprint_m.x() << ',' << g.footprint_m.y() << ',' << g.height_m << ','
           << g.velocity_mps.x() << ',' << g.velocity_mps.y();
  EXPECT_EQ(rows[2 * obstacles + 1], expected.str());
}

TEST_F(SceneCliTest, WritesKittiAndPlain8) {
  ASSERT_EQ(Run(Demo() + " --out " + dir_.string() + " --format kitti"), 0) << Output();
  const cv::Mat kitti = io::ReadDisparity((dir_ / "disparity_000000.png").string());
  ASSERT_EQ(Run(Demo() + " --out " + dir_.string() + " --format plain8"), 0) << Output();
  const cv::Mat plain = io::ReadDisparity((dir_ / "disparity_000000.pgm").string());
  const Frame f = Scene(LoadSceneFile(Demo())).Render(0.0);
  EXPECT_LE(cv::norm(kitti, f.disparity, cv::NORM_INF), 0.5 / 256.0 + 1e-6);
  EXPECT_LE(cv::norm(plain, f.disparity, cv::NORM_INF), 0.5 + 1e-6);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "left_000000.png"));
}

}  // namespace
}  // namespace xhmap::scene
