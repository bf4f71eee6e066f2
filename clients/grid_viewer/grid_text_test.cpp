#include "clients/grid_viewer/grid_text.h"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::clients {
namespace {

// The accessors of a generated nav_msgs/OccupancyGrid that ViewOfMessage
// reads.
struct FakeGridMessage {
  struct Position {
    double x_m, y_m;
    double x() const { return x_m; }
    double y() const { return y_m; }
  };
  struct Origin {
    Position p;
    const Position& position() const { return p; }
  };
  struct Info {
    std::uint32_t w, h;
    float res;
    Origin o;
    std::uint32_t width() const { return w; }
    std::uint32_t height() const { return h; }
    float resolution() const { return res; }
    const Origin& origin() const { return o; }
  };
  Info i;
  std::vector<std::uint8_t> cells;
  const Info& info() const { return i; }
  const std::vector<std::uint8_t>& data() const { return cells; }
};

TEST(GridTextTest, ViewOfAMessageWhoseDataMatchesItsSize) {
  FakeGridMessage g{{3, 2, 0.5f, {{1.0, -2.0}}}, std::vector<std::uint8_t>(6, 100)};
  GridView view;
  ASSERT_TRUE(ViewOfMessage(g, &view));
  EXPECT_EQ(view.width, 3);
  EXPECT_EQ(view.height, 2);
  EXPECT_EQ(view.resolution_m, 0.5);
  EXPECT_EQ(view.origin_x_m, 1.0);
  EXPECT_EQ(view.origin_y_m, -2.0);
  EXPECT_EQ(view.cells, reinterpret_cast<const std::int8_t*>(g.cells.data()));
  g.cells.resize(5);
  EXPECT_FALSE(ViewOfMessage(g, &view));
  g.cells.resize(7);
  EXPECT_FALSE(ViewOfMessage(g, &view));
}

TEST(GridTextTest, ViewOfAMessageRefusesSidesBeyondInt) {
  GridView view;
  // No cells: 0 x (2^31 - 1) matches its data and still fits an int ...
  FakeGridMessage g{{0, 2147483647u, 0.1f, {{0.0, 0.0}}}, {}};
  EXPECT_TRUE(ViewOfMessage(g, &view));
  EXPECT_EQ(view.height, 2147483647);
  // ... one row more does not.
  g.i.h = 2147483648u;
  EXPECT_FALSE(ViewOfMessage(g, &view));
  g.i = {2147483648u, 0, 0.1f, {{0.0, 0.0}}};
  EXPECT_FALSE(ViewOfMessage(g, &view));
}

TEST(GridTextTest, ForwardIsUpAndLeftIsLeft) {
  // 3 cells along x (forward), 2 along y (left); origin puts the robot
  // outside the grid.
  const std::int8_t cells[] = {
      0,  -1, 100,  // y row 0 (rightmost): x = 0, 1, 2
      30, 0,  0,    // y row 1 (leftmost)
  };
  GridView g{{0.1, 3, 2, 1.0, 1.0}, cells};  // resolution, width, height, origin
  const auto lines = DrawGrid(g, 80, 40);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], ".#");  // x = 2: left cell free, right cell occupied
  EXPECT_EQ(lines[1], ". ");  // x = 1: right cell unknown
  EXPECT_EQ(lines[2], "+.");  // x = 0
}

TEST(GridTextTest, MarksRobotAndPoolsLargeGrids) {
  std::vector<std::int8_t> cells(100 * 60, 0);
  cells[10 * 100 + 90] = 80;  // y = 10, x = 90
  GridView g{{0.05, 100, 60, 0.0, -1.5}, cells.data()};
  const auto lines = DrawGrid(g, 30, 50);  // pool 2 along each axis
  ASSERT_EQ(lines.size(), 50u);
  ASSERT_EQ(lines[0].size(), 30u);
  EXPECT_EQ(lines[(99 - 90) / 2][(59 - 10) / 2], '#');
  // robot: x index 0, y index 30
  EXPECT_EQ(lines[99 / 2][(59 - 30) / 2], '^');
}

TEST(GridTextTest, FormatsATrack) {
  TrackLine t;
  t.id = 3;
  t.x_m = 2.054;
  t.y_m = 0.48;
  t.vx_mps = 0.0;
  t.vy_mps = -0.1;
  t.detections = 45;
  t.age_s = 3.04;
  EXPECT_EQ(FormatTrack(t),
            "#3   at x  2.05 y +0.48 m  moving 0.10 m/s (vx +0.00 vy -0.10)  45 hits in 3.0 s");
}

}  // namespace
}  // namespace xhmap::clients
