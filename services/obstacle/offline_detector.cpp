#include "services/obstacle/offline_detector.h"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "services/common/pictures/snapshots.h"
#include "services/obstacle/xh/stage_pictures.h"

namespace xhmap::obstacle {

namespace {

std::vector<pictures::TrackMark> ConfirmedTrackMarks(
    const std::vector<tracking::TrackedObstacle>& tracks) {
  std::vector<pictures::TrackMark> marks;
  for (const tracking::TrackedObstacle& t : tracks) {
    if (!t.confirmed) continue;
    pictures::TrackMark m;
    m.id = static_cast<std::uint32_t>(t.id);
    m.x_m = t.position_m.x();
    m.y_m = t.position_m.y();
    m.vx_mps = t.velocity_mps.x();
    m.vy_mps = t.velocity_mps.y();
    m.width_m = t.width_m;
    marks.push_back(m);
  }
  return marks;
}

// The cells as nav_msgs/OccupancyGrid holds them, one byte each: -1
// (unknown) reads as 255.
void WriteCells(const std::string& path, const grid::OccupancyGrid& grid) {
  cv::Mat cells(grid.height, grid.width, CV_8UC1);
  std::memcpy(cells.data, grid.data.data(), grid.data.size());
  pictures::WriteImage(path, cells, "the grid cells");
}

std::string SummaryLine(const char* name, const std::string& value) {
  return std::string(name) + ": " + value + "\n";
}

}  // namespace

std::string FormatSummary(const DetectSummary& s) {
  char timing[96];
  std::snprintf(timing, sizeof(timing), "%.3f mean, %.3f max", s.mean_ms(), s.max_ms);
  return SummaryLine("frames", std::to_string(s.frames)) +
         SummaryLine("refused frames", std::to_string(s.refused_frames)) +
         SummaryLine("frames with obstacles", std::to_string(s.frames_with_obstacles)) +
         SummaryLine("obstacles", std::to_string(s.obstacles)) +
         SummaryLine("tracks born", std::to_string(s.tracks_born)) +
         SummaryLine("ms per frame", timing);
}

OfflineDetector::OfflineDetector(const ObstacleServiceOptions& options,
                                 const std::string& output_dir, RowFormat format,
                                 const std::optional<geometry::RollPitch>& fixed_tilt)
    : processor_(options),
      fixed_tilt_(fixed_tilt),
      max_disparity_px_(options.pipeline.xh_map.max_disparity_px +
                        options.pipeline.xh_map.bin_width_px),
      output_dir_(output_dir),
      format_(format) {
  std::error_code error;
  std::filesystem::create_directories(output_dir_, error);
  if (error || !std::filesystem::is_directory(output_dir_)) {
    throw std::runtime_error(output_dir_ + ": cannot make the output folder" +
                             (error ? ": " + error.message() : std::string()));
  }
  rows_path_ = output_dir_ + "/" + RowsFileName(format_);
  rows_ = std::fopen(rows_path_.c_str(), "w");
  if (rows_ == nullptr) {
    throw std::runtime_error(rows_path_ + ": cannot write: " + std::strerror(errno));
  }
  std::fputs(RowsHeader(format_).c_str(), rows_);
}

OfflineDetector::~OfflineDetector() {
  try {
    Close();
  } catch (const std::exception&) {
    // Close() reports the error to callers that ask; here it cannot.
  }
}

void OfflineDetector::Close() {
  if (rows_ == nullptr) return;
  const bool failed = std::ferror(rows_) != 0;
  const bool closed = std::fclose(rows_) == 0;
  rows_ = nullptr;
  if (failed || !closed) throw std::runtime_error(rows_path_ + ": cannot write the rows");
}

void OfflineDetector::AddTilt(double stamp_s, const geometry::RollPitch& tilt) {
  if (!fixed_tilt_) processor_.AddTilt(stamp_s, tilt);
}

bool OfflineDetector::Process(std::size_t frame, const cv::Mat& disparity,
                              const geometry::StereoIntrinsics& geometry, double stamp_s) {
  if (fixed_tilt_) processor_.AddTilt(stamp_s, *fixed_tilt_);
  const auto start = std::chrono::steady_clock::now();
  const FrameOutcome outcome = processor_.Process(disparity, geometry, stamp_s);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (outcome == FrameOutcome::kRefused) {
    ++summary_.refused_frames;
    return false;
  }
  ++summary_.frames;
  summary_.total_ms += ms;
  summary_.max_ms = std::max(summary_.max_ms, ms);
  const xh::PipelineResult& result = processor_.pipeline_result();
  summary_.obstacles += result.detections.size();
  if (!result.detections.empty()) ++summary_.frames_with_obstacles;
  summary_.tracks_born += static_cast<std::size_t>(processor_.tracker_result().born);

  for (const ObstacleRow& row : FrameRows(frame, result.detections, processor_.tracks())) {
    std::fputs(FormatRow(row, format_).c_str(), rows_);
  }
  if (std::ferror(rows_) != 0) throw std::runtime_error(rows_path_ + ": cannot write the rows");
  WritePictures(frame, disparity, geometry);
  return true;
}

void OfflineDetector::WritePictures(std::size_t frame, const cv::Mat& disparity,
                                    const geometry::StereoIntrinsics& geometry) {
  const xh::PipelineResult& result = processor_.pipeline_result();
  const FramePicturePaths paths = PicturePaths(output_dir_, frame);
  pictures::WriteGridSnapshots(paths.grid, paths.xhmap, result.grid, &result.xh_map,
                               xh::DetectionMarks(result.detections),
                               ConfirmedTrackMarks(processor_.tracks()));
  // The plain reference stages keep the images the overlay draws; they run
  // on the parameters the frame was processed with.
  const xh::XhStageParams params =
      processor_.pipeline().StageParams(disparity.size(), geometry, processor_.tilt().tilt);
  xh::XhStageStats stats;
  overlay_stage_.Run(disparity, params, overlay_map_, stats);
  pictures::WritePngAtomically(paths.floor,
                               xh::RenderFloorOverlay(overlay_stage_, params, max_disparity_px_));
  WriteCells(paths.cells, result.grid);
}

}  // namespace xhmap::obstacle
