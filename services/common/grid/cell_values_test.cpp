#include "services/common/grid/cell_values.h"

#include <gtest/gtest.h>

namespace xhmap::grid {
namespace {

// The values every producer and consumer relies on (nav_msgs/OccupancyGrid).
TEST(CellValuesTest, RosConventions) {
  EXPECT_EQ(kOccupancyUnknown, -1);
  EXPECT_EQ(kOccupancyFree, 0);
  EXPECT_EQ(kOccupancyMax, 100);
}

// Trinary obstacle cells are Nav2's default lethal_cost_threshold (100):
// its static layer reads 99 as free.
TEST(CellValuesTest, TrinaryObstacleIsNav2Lethal) { EXPECT_EQ(kOccupancyObstacle, 100); }

// Graded obstacle cells start at 65, above what readers show as occupied.
TEST(CellValuesTest, GradedObstacleMinimum) {
  EXPECT_EQ(kOccupancyObstacleMin, 65);
  EXPECT_LT(kOccupancyObstacleMin, kOccupancyObstacle);
}

TEST(CellValuesTest, ShownOccupiedFromFifty) {
  EXPECT_EQ(kOccupancyShownOccupiedMin, 50);
  EXPECT_FALSE(IsShownOccupied(49));
  EXPECT_TRUE(IsShownOccupied(50));
  EXPECT_TRUE(IsShownOccupied(kOccupancyObstacleMin));
  EXPECT_TRUE(IsShownOccupied(kOccupancyMax));
  EXPECT_FALSE(IsShownOccupied(kOccupancyUnknown));
  EXPECT_FALSE(IsShownOccupied(kOccupancyFree));
}

}  // namespace
}  // namespace xhmap::grid
