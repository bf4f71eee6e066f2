#include "services/obstacle/xh/occupancy_grid.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "services/obstacle/xh/xh_map_testing.h"

namespace xhmap::xh {
namespace {

using testing::MakeXhMap;
using testing::SetCell;

constexpr double kPrecision = 1e-9;

// With B = 1 m a pixel at d = 10 px covers 0.01 m^2.
EvidenceOptions Evidence() {
  EvidenceOptions e;
  e.occupied_min_count = 20;
  e.occupied_min_area_m2 = 0.2;
  e.saturation_area_m2 = 1.2;
  e.free_min_floor_pixels = 5;
  return e;
}

// The same with graded obstacle values (65..100).
EvidenceOptions GradedEvidence() {
  EvidenceOptions e = Evidence();
  e.cell_values = CellValues::kGraded;
  return e;
}

// 4 bands of 10 columns (40 px image), bins for d = 10..14.
XhMap SmallMap() { return MakeXhMap(4, 10.0, 14.0, 40); }

TEST(OccupancyGridTest, EvidenceTableGraded) {
  const EvidenceOptions e = GradedEvidence();
  EXPECT_NEAR(VisibleAreaM2(70, 10.0, 1.0), 0.7, 1e-12);
  EXPECT_EQ(OccupancyFromEvidence(0, 10.0, 1.0, e), grid::kOccupancyFree);
  EXPECT_EQ(OccupancyFromEvidence(19, 10.0, 1.0, e), grid::kOccupancyFree);  // too few pixels
  EXPECT_EQ(OccupancyFromEvidence(20, 10.0, 1.0, e), 65);                    // 0.2 m^2
  EXPECT_EQ(OccupancyFromEvidence(70, 10.0, 1.0, e), 83);                    // 65 + 35 * 0.5
  EXPECT_EQ(OccupancyFromEvidence(120, 10.0, 1.0, e), 100);
  EXPECT_EQ(OccupancyFromEvidence(100000, 10.0, 1.0, e), 100);
  // The same 70 pixels twice as near cover a quarter of the area: too small.
  EXPECT_EQ(OccupancyFromEvidence(70, 20.0, 1.0, e), grid::kOccupancyFree);
  EXPECT_TRUE(IsObstacleCell(80, 20.0, 1.0, e));
  EXPECT_FALSE(IsObstacleCell(79, 20.0, 1.0, e));
  EXPECT_FALSE(IsObstacleCell(100, 0.0, 1.0, e));
}

// Trinary (the default): the same cells, each obstacle cell 100.
TEST(OccupancyGridTest, EvidenceTableTrinary) {
  const EvidenceOptions e = Evidence();
  ASSERT_EQ(e.cell_values, CellValues::kTrinary);
  EXPECT_EQ(OccupancyFromEvidence(19, 10.0, 1.0, e), grid::kOccupancyFree);
  EXPECT_EQ(OccupancyFromEvidence(20, 10.0, 1.0, e), grid::kOccupancyObstacle);
  EXPECT_EQ(OccupancyFromEvidence(70, 10.0, 1.0, e), grid::kOccupancyObstacle);
  EXPECT_EQ(OccupancyFromEvidence(70, 20.0, 1.0, e), grid::kOccupancyFree);
}

TEST(OccupancyGridTest, CellValuesFreeInFrontUnknownBehind) {
  XhMap m = SmallMap();
  for (auto& f : m.floor_counts) f = 10;     // floor seen everywhere
  SetCell(m, 1, 2, 70, 15.0, 12.0);          // obstacle in band 1 at d = 12
  SetCell(m, 1, 0, 200, 15.0, 10.0);         // a farther one behind it
  m.floor_counts[m.layout.Index(2, 4)] = 2;  // band 2, nearest bin: too little floor
  std::vector<std::int8_t> v;
  XhCellValues(m, 1.0, GradedEvidence(), v);
  const XhMapLayout& l = m.layout;
  EXPECT_EQ(v[l.Index(1, 4)], grid::kOccupancyFree);  // nearer than the obstacle
  EXPECT_EQ(v[l.Index(1, 3)], grid::kOccupancyFree);
  EXPECT_EQ(v[l.Index(1, 2)], 75);                       // 70 px at d = 12: 0.486 m^2
  EXPECT_EQ(v[l.Index(1, 1)], grid::kOccupancyUnknown);  // occluded
  EXPECT_EQ(v[l.Index(1, 0)], 100);                      // seen past the nearer one
  EXPECT_EQ(v[l.Index(0, 0)], grid::kOccupancyFree);     // no obstacle in band 0
  EXPECT_EQ(v[l.Index(2, 4)], grid::kOccupancyUnknown);  // not enough floor seen
  EXPECT_EQ(v[l.Index(2, 3)], grid::kOccupancyFree);
}

GroundProjection Projection() {
  GroundProjection p;
  p.geometry = geometry::StereoIntrinsics{20.0, 1.0, 19.5, 10.0};  // f B = 20 px m
  p.camera_height_m = 0.5;
  p.pitch_rad = 0.0;
  return p;
}

// A grid from x = 0 and y = -2 m; by default 0.1 m cells, x in [0, 3) and y
// in [-2, 2).
GridOptions Grid(double resolution_m = 0.1, int width_cells = 30, int height_cells = 40) {
  GridOptions g;
  g.resolution_m = resolution_m;
  g.width_cells = width_cells;
  g.height_cells = height_cells;
  g.origin_x_m = 0.0;
  g.origin_y_m = -2.0;
  return g;
}

// 'm' rasterised into a grid of 'g' with Evidence() and Projection().
OccupancyGrid Rasterized(const XhMap& m, const GridOptions& g) {
  GridRasterizer r(g, Evidence());
  OccupancyGrid grid;
  r.Rasterize(m, Projection(), grid);
  return grid;
}

TEST(OccupancyGridTest, RasterisesIntoBaseLink) {
  XhMap m = SmallMap();
  for (auto& f : m.floor_counts) f = 10;
  // d = 12 -> Z = 20 / 12 = 1.667 m. Band 3 (columns 30..39) is right of the
  // axis: base_link y < 0. Centroid column 35 -> X = 15.5 / 20 * 1.667.
  SetCell(m, 3, 2, 200, 35.0, 12.0);
  const OccupancyGrid grid = Rasterized(m, Grid());
  ASSERT_EQ(grid.data.size(), 30u * 40u);
  EXPECT_EQ(grid.width, 30);
  EXPECT_EQ(grid.height, 40);
  const double z = 20.0 / 12.0;
  int col = 0, row = 0;
  ASSERT_TRUE(grid.CellOf(z, -(35.0 - 19.5) / 20.0 * z, col, row));
  EXPECT_EQ(grid.At(col, row), 100);
  // Data is row-major from the origin, columns along x.
  EXPECT_EQ(grid.data[static_cast<std::size_t>(row) * grid.width + col], 100);
  // Left of the image (positive y) and in front of it: free.
  ASSERT_TRUE(grid.CellOf(1.8, 0.3, col, row));
  EXPECT_EQ(grid.At(col, row), grid::kOccupancyFree);
  // Behind the obstacle in its band (d about 10.3): unknown.
  ASSERT_TRUE(grid.CellOf(1.9, -1.3, col, row));
  EXPECT_EQ(grid.At(col, row), grid::kOccupancyUnknown);
  // Outside the field of view (beside the robot) and nearer than the range.
  ASSERT_TRUE(grid.CellOf(0.5, 1.9, col, row));
  EXPECT_EQ(grid.At(col, row), grid::kOccupancyUnknown);
  ASSERT_TRUE(grid.CellOf(1.3, 0.0, col, row));  // d = 15.4 > 14.5
  EXPECT_EQ(grid.At(col, row), grid::kOccupancyUnknown);
  int occupied = 0;
  for (const auto v : grid.data) occupied += v > 0;
  EXPECT_GT(occupied, 0);
}

TEST(OccupancyGridTest, NothingFreePastTheDepthTheFloorWasSeenTo) {
  XhMap m = SmallMap();
  for (auto& f : m.floor_counts) f = 10;
  GridRasterizer r(Grid(), Evidence());
  OccupancyGrid grid;
  // The level camera's depth of the cell centred 1.75 m ahead on the axis
  // is 1.75 m: free while the floor was seen to 1.76 m, unknown to 1.74 m.
  r.Rasterize(m, Projection(), grid, 1.76);
  int col = 0, row = 0;
  ASSERT_TRUE(grid.CellOf(1.75, 0.05, col, row));
  EXPECT_EQ(grid.At(col, row), grid::kOccupancyFree);
  r.Rasterize(m, Projection(), grid, 1.74);
  EXPECT_EQ(grid.At(col, row), grid::kOccupancyUnknown);
  ASSERT_TRUE(grid.CellOf(1.65, 0.05, col, row));  // nearer: still free
  EXPECT_EQ(grid.At(col, row), grid::kOccupancyFree);
}

TEST(OccupancyGridTest, NarrowNearCellStillMarksItsCentroid) {
  XhMap m = SmallMap();
  SetCell(m, 0, 4, 60, 4.0, 14.2);                            // one near cell, about 4 cm deep
  const OccupancyGrid grid = Rasterized(m, Grid(0.5, 6, 8));  // cells much coarser than the bin
  const double z = 20.0 / 14.2;
  int col = 0, row = 0;
  ASSERT_TRUE(grid.CellOf(z, -(4.0 - 19.5) / 20.0 * z, col, row));
  EXPECT_GE(grid.At(col, row), grid::kOccupancyObstacleMin);
}

// A near bin shallower than a grid cell fills its band's whole width at
// its depth, not only the cell of its centroid.
TEST(OccupancyGridTest, NearCellMarksItsBandsWidth) {
  XhMap m = SmallMap();
  // Band 1 (columns 10..19), d = 14: Z = 1.4286 m, y from 0.036 (column 19)
  // to 0.679 m (column 10). The bin spans Z 1.379..1.481 m; the grid cell
  // centres at x = 1.375 m lie outside it.
  SetCell(m, 1, 4, 100, 14.5, 14.0);
  const OccupancyGrid grid = Rasterized(m, Grid(0.25, 12, 16));
  const double x = 20.0 / 14.0;
  int col = 0, row = 0;
  for (const double y : {0.1, 0.4, 0.6}) {
    ASSERT_TRUE(grid.CellOf(x, y, col, row));
    EXPECT_GE(grid.At(col, row), grid::kOccupancyObstacleMin) << "y " << y;
  }
  for (const double y : {-0.1, 0.8}) {  // the neighbouring bands' columns
    ASSERT_TRUE(grid.CellOf(x, y, col, row));
    EXPECT_LT(grid.At(col, row), grid::kOccupancyObstacleMin) << "y " << y;
  }
}

// Pooling: 8 bands of 5 columns; band 3 (columns 15..19) at d = 11, 12 and
// 13 (Z 1.82, 1.67, 1.54 m) lies inside one 0.5 m grid cell, x in
// [1.5, 2.0) and y in [0, 0.5). The area threshold is lowered to 0.05 m^2
// so that the count decides: 20 pooled pixels make an obstacle, 19 do not,
// and no cell of 7 is one on its own.
class PooledEvidenceTest : public ::testing::Test {
 protected:
  static OccupancyGrid Rasterize(std::uint32_t c11, std::uint32_t c12, std::uint32_t c13, bool pool,
                                 double min_area_m2 = 0.05) {
    XhMap m = MakeXhMap(8, 10.0, 14.0, 40);
    SetCell(m, 3, 1, c11, 17.0, 11.0);
    SetCell(m, 3, 2, c12, 17.0, 12.0);
    SetCell(m, 3, 3, c13, 17.0, 13.0);
    EvidenceOptions e = Evidence();
    e.occupied_min_area_m2 = min_area_m2;
    e.pool_in_grid_cells = pool;
    GridRasterizer r(Grid(0.5, 6, 8), e);
    OccupancyGrid grid;
    r.Rasterize(m, Projection(), grid);
    return grid;
  }
  static std::int8_t Pooled(const OccupancyGrid& grid) {
    int col = 0, row = 0;
    EXPECT_TRUE(grid.CellOf(1.75, 0.25, col, row));
    return grid.At(col, row);
  }
  static int Obstacles(const OccupancyGrid& grid) {
    int n = 0;
    for (const auto v : grid.data) n += v >= grid::kOccupancyObstacleMin;
    return n;
  }
};

TEST_F(PooledEvidenceTest, PixelsOfSmallCellsAddUpInTheirGridCell) {
  EXPECT_EQ(Pooled(Rasterize(7, 7, 6, true)), grid::kOccupancyObstacle);
  EXPECT_EQ(Obstacles(Rasterize(7, 7, 6, true)), 1);
  EXPECT_LT(Pooled(Rasterize(7, 6, 6, true)), grid::kOccupancyObstacleMin);
  EXPECT_EQ(Obstacles(Rasterize(7, 6, 6, true)), 0);
  // Without pooling the same cells are nothing.
  EXPECT_EQ(Obstacles(Rasterize(7, 7, 6, false)), 0);
}

// The 20 pixels at d = 11..13 cover 0.142 m^2 (B = 1 m): an area threshold
// just below that pools them to an obstacle, just above it does not.
TEST_F(PooledEvidenceTest, ThePooledAreaMustPassToo) {
  const double area = 7.0 / 121.0 + 7.0 / 144.0 + 6.0 / 169.0;
  EXPECT_EQ(Pooled(Rasterize(7, 7, 6, true, area - 1e-6)), grid::kOccupancyObstacle);
  EXPECT_LT(Pooled(Rasterize(7, 7, 6, true, area + 1e-6)), grid::kOccupancyObstacleMin);
}

// A pooled cell that does not pass leaves an unknown cell unknown.
TEST_F(PooledEvidenceTest, ANonObstacleLeavesTheCellAsItWas) {
  const OccupancyGrid pooled = Rasterize(7, 6, 6, true);
  const OccupancyGrid plain = Rasterize(7, 6, 6, false);
  EXPECT_EQ(pooled.data, plain.data);
}

TEST(OccupancyGridTest, PitchMovesCellsForward) {
  GroundProjection p = Projection();
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  p.ToBase(19.5, 2.0, x0, y0);
  EXPECT_NEAR(x0, 2.0, kPrecision);
  EXPECT_NEAR(y0, 0.0, kPrecision);
  p.pitch_rad = 0.1;
  p.ToBase(19.5, 2.0, x1, y1);
  EXPECT_NEAR(x1, 2.0 / std::cos(0.1) - 0.25 * std::tan(0.1), kPrecision);
  double u = 0.0, z = 0.0;
  ASSERT_TRUE(p.FromBase(x1, -0.3, u, z));
  EXPECT_NEAR(z, 2.0, kPrecision);
  EXPECT_NEAR(u, 19.5 + 20.0 * 0.3 / 2.0, kPrecision);
  EXPECT_FALSE(p.FromBase(-1.0, 0.0, u, z));
}

TEST(OccupancyGridTest, RefusesBadOptions) {
  GridOptions g = Grid();
  g.resolution_m = 0.0;
  EXPECT_THROW(GridRasterizer(g, Evidence()), std::invalid_argument);
  EvidenceOptions e = Evidence();
  e.saturation_area_m2 = 0.1;
  EXPECT_THROW(GridRasterizer(Grid(), e), std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::xh
