#include "services/obstacle/obstacle_options.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "services/common/config/dictionary.h"
#include "services/common/testing/error_of.h"

namespace xhmap::obstacle {
namespace {

using xhmap::testing::ErrorOf;

// The obstacle section with the repository's pipeline file and 'limits'.
// 'extra' holds further keys of the section, one per line.
ObstacleServiceOptions Load(const std::string& limits, const std::string& extra = "") {
  const char* root = std::getenv("XHMAP_SOURCE_DIR");
  const std::string config_dir = std::string(root ? root : ".") + "/config";
  const config::Dictionary d = config::Dictionary::LoadString(
      "pipeline_file: pipeline.yaml\nlimits: {" + limits + "}\n" + extra, "obstacle.yaml");
  return CreateObstacleServiceOptions(d, config_dir);
}

std::string LoadError(const std::string& limits) {
  return ErrorOf<config::ConfigError>([&] { Load(limits); });
}

TEST(ObstacleOptionsTest, ImuQueueHoldsASecondOfA50HzStreamByDefault) {
  EXPECT_EQ(Load("").limits.max_queued_imu_samples, 50);
  EXPECT_EQ(Load("").limits.max_queued_frames, 2);
}

TEST(ObstacleOptionsTest, ImuQueueIsBoundedBothWays) {
  EXPECT_EQ(Load("max_queued_imu_samples: 1").limits.max_queued_imu_samples, 1);
  EXPECT_EQ(Load("max_queued_imu_samples: 1000").limits.max_queued_imu_samples, 1000);
  EXPECT_NE(LoadError("max_queued_imu_samples: 0").find("limits.max_queued_imu_samples"),
            std::string::npos)
      << LoadError("max_queued_imu_samples: 0");
  EXPECT_NE(LoadError("max_queued_imu_samples: 1001").find("limits.max_queued_imu_samples"),
            std::string::npos);
}

TEST(ObstacleOptionsTest, GridFrameIsBaseLinkOrAValidFrameId) {
  EXPECT_EQ(Load("").frame_id, "base_link");
  EXPECT_EQ(Load("", "frame_id: robot1/base_link\n").frame_id, "robot1/base_link");
  EXPECT_EQ(ErrorOf<config::ConfigError>([] { Load("", "frame_id: ''\n"); }),
            "obstacle.yaml: frame_id: got '', expected a non-empty frame id");
  EXPECT_NE(ErrorOf<config::ConfigError>([] {
              Load("", "frame_id: base link\n");
            }).find("frame_id: got 'base link', expected letters, digits"),
            std::string::npos);
}

// The IMU's known lag: 0 by default, [0, 1] s.
TEST(ObstacleOptionsTest, TiltLatencyIsZeroByDefaultAndBounded) {
  EXPECT_EQ(Load("").tilt_latency_s, 0.0);
  EXPECT_DOUBLE_EQ(Load("", "tilt_latency_s: 0.05\n").tilt_latency_s, 0.05);
  EXPECT_DOUBLE_EQ(Load("", "tilt_latency_s: 1.0\n").tilt_latency_s, 1.0);
  EXPECT_NE(ErrorOf<config::ConfigError>([] {
              Load("", "tilt_latency_s: -0.01\n");
            }).find("tilt_latency_s: got -0.01"),
            std::string::npos);
  EXPECT_NE(ErrorOf<config::ConfigError>([] {
              Load("", "tilt_latency_s: 1.01\n");
            }).find("tilt_latency_s: got 1.01"),
            std::string::npos);
}

TEST(ObstacleOptionsTest, DiscMapIsOffByDefaultAndChecked) {
  EXPECT_FALSE(Load("").publish_disc_map);
  const ObstacleServiceOptions o =
      Load("",
           "publish_disc_map: true\ndisc_map: {scale_px_per_count: 0.02, max_diameter_px: 30,"
           " resolution_m: 0.05, width_m: 10, depth_m: 204.8}\n");
  EXPECT_TRUE(o.publish_disc_map);
  EXPECT_DOUBLE_EQ(o.disc_map.scale_px_per_count, 0.02);
  EXPECT_DOUBLE_EQ(o.disc_map.max_diameter_px, 30.0);
  EXPECT_DOUBLE_EQ(o.disc_map.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(o.disc_map.width_m, 10.0);
  EXPECT_DOUBLE_EQ(o.disc_map.depth_m, 204.8);  // 4096 pixels, the most
  EXPECT_NE(ErrorOf<config::ConfigError>([] {
              Load("", "disc_map: {resolution_m: 0.05, depth_m: 204.85}\n");
            }).find("disc_map.depth_m: at most 4096 pixels"),
            std::string::npos);
  EXPECT_NE(ErrorOf<config::ConfigError>([] {
              Load("", "disc_map: {scale_px_per_count: 0}\n");
            }).find("disc_map.scale_px_per_count"),
            std::string::npos);
}

}  // namespace
}  // namespace xhmap::obstacle
