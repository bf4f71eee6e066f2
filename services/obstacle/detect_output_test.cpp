#include "services/obstacle/detect_output.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace xhmap::obstacle {
namespace {

ObstacleRow TrackRow() {
  ObstacleRow r;
  r.frame = 12;
  r.kind = RowKind::kTrack;
  r.id = 7;
  r.x_m = 2.4;
  r.y_m = -0.59;
  r.width_m = 0.25;
  r.depth_m = 0.125;
  r.has_covariance = true;
  r.cov_xx_m2 = 0.01;
  r.cov_xy_m2 = -0.002;
  r.cov_yy_m2 = 0.0004;
  return r;
}

TEST(DetectOutputTest, CsvRowHasTheHeadersFields) {
  EXPECT_EQ(RowsHeader(RowFormat::kCsv),
            "frame,kind,id,x_m,y_m,width_m,depth_m,cov_xx_m2,cov_xy_m2,cov_yy_m2\n");
  EXPECT_EQ(FormatRow(TrackRow(), RowFormat::kCsv),
            "12,track,7,2.4000,-0.5900,0.2500,0.1250,0.01,-0.002,0.0004\n");
  ObstacleRow d = TrackRow();
  d.kind = RowKind::kDetection;
  d.has_covariance = false;
  EXPECT_EQ(FormatRow(d, RowFormat::kCsv), "12,detection,7,2.4000,-0.5900,0.2500,0.1250,,,\n");
}

TEST(DetectOutputTest, JsonLineHasCovarianceOrNull) {
  EXPECT_EQ(RowsHeader(RowFormat::kJson), "");
  EXPECT_EQ(FormatRow(TrackRow(), RowFormat::kJson),
            "{\"frame\":12,\"kind\":\"track\",\"id\":7,\"x_m\":2.4000,\"y_m\":-0.5900,"
            "\"width_m\":0.2500,\"depth_m\":0.1250,\"covariance_m2\":[0.01,-0.002,0.0004]}\n");
  ObstacleRow d = TrackRow();
  d.kind = RowKind::kDetection;
  d.has_covariance = false;
  EXPECT_EQ(FormatRow(d, RowFormat::kJson),
            "{\"frame\":12,\"kind\":\"detection\",\"id\":7,\"x_m\":2.4000,\"y_m\":-0.5900,"
            "\"width_m\":0.2500,\"depth_m\":0.1250,\"covariance_m2\":null}\n");
}

TEST(DetectOutputTest, NonFiniteNumbersAreEmptyOrNull) {
  ObstacleRow r = TrackRow();
  r.x_m = std::numeric_limits<double>::quiet_NaN();
  r.cov_yy_m2 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FormatRow(r, RowFormat::kCsv), "12,track,7,,-0.5900,0.2500,0.1250,0.01,-0.002,\n");
  EXPECT_EQ(FormatRow(r, RowFormat::kJson),
            "{\"frame\":12,\"kind\":\"track\",\"id\":7,\"x_m\":null,\"y_m\":-0.5900,"
            "\"width_m\":0.2500,\"depth_m\":0.1250,\"covariance_m2\":[0.01,-0.002,null]}\n");
}

TEST(DetectOutputTest, FrameRowsAreDetectionsThenConfirmedTracks) {
  std::vector<xh::Detection> detections(2);
  detections[0].x_m = 1.5;
  detections[0].y_m = 0.2;
  detections[0].width_m = 0.3;
  detections[0].depth_extent_m = 0.1;
  detections[1].x_m = 3.0;
  std::vector<tracking::TrackedObstacle> tracks(2);
  tracks[0].id = 4;
  tracks[0].confirmed = false;  // tentative: not a row
  tracks[1].id = 9;
  tracks[1].confirmed = true;
  tracks[1].position_m = Eigen::Vector2d(2.0, -1.0);
  tracks[1].position_covariance_m2 << 0.04, 0.01, 0.01, 0.09;
  tracks[1].width_m = 0.5;
  tracks[1].depth_m = 0.2;
  const std::vector<ObstacleRow> rows = FrameRows(3, detections, tracks);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].kind, RowKind::kDetection);
  EXPECT_EQ(rows[0].id, 1u);
  EXPECT_DOUBLE_EQ(rows[0].x_m, 1.5);
  EXPECT_DOUBLE_EQ(rows[0].width_m, 0.3);
  EXPECT_DOUBLE_EQ(rows[0].depth_m, 0.1);
  EXPECT_FALSE(rows[0].has_covariance);
  EXPECT_EQ(rows[1].id, 2u);
  EXPECT_DOUBLE_EQ(rows[1].x_m, 3.0);
  EXPECT_EQ(rows[2].kind, RowKind::kTrack);
  EXPECT_EQ(rows[2].id, 9u);
  EXPECT_EQ(rows[2].frame, 3u);
  EXPECT_DOUBLE_EQ(rows[2].y_m, -1.0);
  EXPECT_TRUE(rows[2].has_covariance);
  EXPECT_DOUBLE_EQ(rows[2].cov_xy_m2, 0.01);
  EXPECT_DOUBLE_EQ(rows[2].cov_yy_m2, 0.09);
}

TEST(DetectOutputTest, PicturePathsPerFrame) {
  const FramePicturePaths p = PicturePaths("out", 42);
  EXPECT_EQ(p.grid, "out/frame_000042_grid.png");
  EXPECT_EQ(p.xhmap, "out/frame_000042_xhmap.png");
  EXPECT_EQ(p.floor, "out/frame_000042_floor.png");
  EXPECT_EQ(p.cells, "out/frame_000042_cells.pgm");
  EXPECT_EQ(PicturePaths("o", 1234567).grid, "o/frame_1234567_grid.png");
  EXPECT_EQ(RowsFileName(RowFormat::kCsv), "obstacles.csv");
  EXPECT_EQ(RowsFileName(RowFormat::kJson), "obstacles.jsonl");
}

}  // namespace
}  // namespace xhmap::obstacle
