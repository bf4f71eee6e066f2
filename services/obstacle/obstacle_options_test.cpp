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
ObstacleServiceOptions Load(const std::string& limits) {
  const char* root = std::getenv("XHMAP_SOURCE_DIR");
  const std::string config_dir = std::string(root ? root : ".") + "/config";
  const config::Dictionary d = config::Dictionary::LoadString(
      "pipeline_file: pipeline.yaml\nlimits: {" + limits + "}\n", "obstacle.yaml");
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

}  // namespace
}  // namespace xhmap::obstacle
