#include "services/obstacle/detect_output.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace xhmap::obstacle {

namespace {

const char* KindName(RowKind kind) { return kind == RowKind::kTrack ? "track" : "detection"; }

// A number as a field: 4 decimals for positions and sizes, 6 significant
// digits for covariances; 'missing' when it is not finite.
std::string Number(double value, const char* format, const char* missing) {
  if (!std::isfinite(value)) return missing;
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

constexpr char kMetres[] = "%.4f";
constexpr char kSquareMetres[] = "%.6g";

}  // namespace

std::string RowsFileName(RowFormat format) {
  return format == RowFormat::kCsv ? "obstacles.csv" : "obstacles.jsonl";
}

std::string RowsHeader(RowFormat format) {
  if (format != RowFormat::kCsv) return "";
  return "frame,kind,id,x_m,y_m,width_m,depth_m,cov_xx_m2,cov_xy_m2,cov_yy_m2\n";
}

std::string FormatRow(const ObstacleRow& row, RowFormat format) {
  const bool csv = format == RowFormat::kCsv;
  const char* missing = csv ? "" : "null";
  char head[96];
  if (csv) {
    std::snprintf(head, sizeof(head), "%zu,%s,%" PRIu64, row.frame, KindName(row.kind), row.id);
  } else {
    std::snprintf(head, sizeof(head), "{\"frame\":%zu,\"kind\":\"%s\",\"id\":%" PRIu64, row.frame,
                  KindName(row.kind), row.id);
  }
  std::string text = head;
  const auto field = [&](const char* name, double value, const char* number_format) {
    text += csv ? "," : std::string(",\"") + name + "\":";
    text += Number(value, number_format, missing);
  };
  field("x_m", row.x_m, kMetres);
  field("y_m", row.y_m, kMetres);
  field("width_m", row.width_m, kMetres);
  field("depth_m", row.depth_m, kMetres);
  if (csv) {
    if (row.has_covariance) {
      for (const double c : {row.cov_xx_m2, row.cov_xy_m2, row.cov_yy_m2}) {
        text += "," + Number(c, kSquareMetres, missing);
      }
    } else {
      text += ",,,";
    }
    return text + "\n";
  }
  if (!row.has_covariance) return text + ",\"covariance_m2\":null}\n";
  text += ",\"covariance_m2\":[" + Number(row.cov_xx_m2, kSquareMetres, missing) + "," +
          Number(row.cov_xy_m2, kSquareMetres, missing) + "," +
          Number(row.cov_yy_m2, kSquareMetres, missing) + "]}\n";
  return text;
}

std::vector<ObstacleRow> FrameRows(std::size_t frame, const std::vector<xh::Detection>& detections,
                                   const std::vector<tracking::TrackedObstacle>& tracks) {
  std::vector<ObstacleRow> rows;
  rows.reserve(detections.size() + tracks.size());
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const xh::Detection& d = detections[i];
    ObstacleRow r;
    r.frame = frame;
    r.kind = RowKind::kDetection;
    r.id = i + 1;
    r.x_m = d.x_m;
    r.y_m = d.y_m;
    r.width_m = d.width_m;
    r.depth_m = d.depth_extent_m;
    rows.push_back(r);
  }
  for (const tracking::TrackedObstacle& t : tracks) {
    if (!t.confirmed) continue;
    ObstacleRow r;
    r.frame = frame;
    r.kind = RowKind::kTrack;
    r.id = t.id;
    r.x_m = t.position_m.x();
    r.y_m = t.position_m.y();
    r.width_m = t.width_m;
    r.depth_m = t.depth_m;
    r.has_covariance = true;
    r.cov_xx_m2 = t.position_covariance_m2(0, 0);
    r.cov_xy_m2 = t.position_covariance_m2(0, 1);
    r.cov_yy_m2 = t.position_covariance_m2(1, 1);
    rows.push_back(r);
  }
  return rows;
}

FramePicturePaths PicturePaths(const std::string& dir, std::size_t frame) {
  char stem[32];
  std::snprintf(stem, sizeof(stem), "/frame_%06zu_", frame);
  const std::string base = dir + stem;
  return {base + "grid.png", base + "xhmap.png", base + "floor.png", base + "cells.pgm"};
}

}  // namespace xhmap::obstacle
