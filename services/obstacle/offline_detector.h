#ifndef XHMAP_OBSTACLE_OFFLINE_DETECTOR_H_
#define XHMAP_OBSTACLE_OFFLINE_DETECTOR_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "services/obstacle/detect_output.h"
#include "services/obstacle/frame_processor.h"
#include "services/obstacle/obstacle_options.h"
#include "services/obstacle/xh/reference_xh_stage.h"

namespace xhmap::obstacle {

// Counts and timing of an offline run.
struct DetectSummary {
  std::size_t frames = 0;                 // processed (refused ones not included)
  std::size_t refused_frames = 0;         // the pipeline refused them
  std::size_t frames_with_obstacles = 0;  // at least one detection
  std::size_t obstacles = 0;              // detections over all frames
  std::size_t tracks_born = 0;            // tracks the tracker started
  double total_ms = 0.0;                  // pipeline and tracker time, pictures excluded
  double max_ms = 0.0;
  double mean_ms() const { return frames > 0 ? total_ms / frames : 0.0; }
};

// The summary as --summary prints it: one "name: value" line each.
std::string FormatSummary(const DetectSummary& summary);

// The obstacle service's per-frame work (FrameProcessor: pipeline and
// tracker across frames) on frames read from files, writing per frame the
// grid, XH-map and floor overlay pictures, the grid's cells and the
// obstacle rows into one folder.
class OfflineDetector {
 public:
  // Creates 'output_dir' when missing and opens the rows file in it.
  // Throws std::invalid_argument for options the pipeline or tracker
  // refuses, std::runtime_error naming the path when the output cannot be
  // made. 'fixed_tilt' replaces the tilt of every frame (else IMU samples
  // given to AddTilt, else the calibration's).
  OfflineDetector(const ObstacleServiceOptions& options, const std::string& output_dir,
                  RowFormat format, const std::optional<geometry::RollPitch>& fixed_tilt);
  ~OfflineDetector();
  OfflineDetector(const OfflineDetector&) = delete;
  OfflineDetector& operator=(const OfflineDetector&) = delete;

  // An IMU sample (ignored with a fixed tilt).
  void AddTilt(double stamp_s, const geometry::RollPitch& tilt);

  // Runs frame number 'frame' and writes its files. Returns false when the
  // pipeline refused it (refusal() says why; nothing is written). Throws
  // std::runtime_error naming the file when an output cannot be written.
  bool Process(std::size_t frame, const cv::Mat& disparity,
               const geometry::StereoIntrinsics& geometry, double stamp_s);

  const std::string& refusal() const { return processor_.refusal(); }
  const DetectSummary& summary() const { return summary_; }
  // Flushes and closes the rows file; throws std::runtime_error naming it
  // when that fails. Called by the destructor too (which swallows the error).
  void Close();

 private:
  void WritePictures(std::size_t frame, const cv::Mat& disparity,
                     const geometry::StereoIntrinsics& geometry);

  FrameProcessor processor_;
  std::optional<geometry::RollPitch> fixed_tilt_;
  double max_disparity_px_;
  std::string output_dir_;
  RowFormat format_;
  std::string rows_path_;
  std::FILE* rows_ = nullptr;
  xh::ReferenceXhStage overlay_stage_;
  xh::XhMap overlay_map_;
  DetectSummary summary_;
};

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_OFFLINE_DETECTOR_H_
