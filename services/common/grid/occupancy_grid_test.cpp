#include "services/common/grid/occupancy_grid.h"

#include <gtest/gtest.h>

namespace xhmap::grid {
namespace {

constexpr double kPrecision = 1e-9;

TEST(GridLayoutTest, CellGeometry) {
  OccupancyGrid g;
  g.resolution_m = 0.1;
  g.width = 30;
  g.height = 40;
  g.origin_y_m = -2.0;
  int col = 0, row = 0;
  ASSERT_TRUE(g.CellOf(1.55, 0.05, col, row));
  EXPECT_EQ(col, 15);
  EXPECT_EQ(row, 20);
  EXPECT_FALSE(g.CellOf(-0.01, 0.0, col, row));
  EXPECT_FALSE(g.CellOf(1.0, 2.0, col, row));
  double x = 0.0, y = 0.0;
  g.CellCentre(15, 20, x, y);
  EXPECT_NEAR(x, 1.55, kPrecision);
  EXPECT_NEAR(y, 0.05, kPrecision);
}

TEST(GridLayoutTest, RowMajorFromTheOrigin) {
  OccupancyGrid g;
  g.width = 3;
  g.height = 2;
  g.data = {0, 1, 2, 3, 4, 5};
  EXPECT_EQ(g.Index(2, 1), 5u);
  EXPECT_EQ(g.At(0, 1), 3);
  EXPECT_EQ(g.At(2, 0), 2);
}

}  // namespace
}  // namespace xhmap::grid
