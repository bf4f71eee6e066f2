#ifndef XHMAP_STEREO_CAMERA_CORE_H_
#define XHMAP_STEREO_CAMERA_CORE_H_

#include <memory>
#include <optional>

#include "services/camera/scene/scene.h"
#include "services/camera/stereo/disparity_pipeline.h"
#include "services/camera/stereo/frame_source.h"
#include "services/camera/stereo/media_source_options.h"
#include "services/camera/stereo/media_sources.h"
#include "services/camera/stereo/option_problem.h"
#include "services/camera/stereo/scene_source.h"
#include "services/common/mcap/recording_playback.h"

namespace xhmap::stereo {

enum class SourceType {
  kScene,   // synthetic scene (textured pair or ground truth)
  kFiles,   // image pairs from files
  kVideo,   // cv::VideoCapture devices
  kReplay,  // recorded disparity files
  // A recorded rt/stereo/disparity topic (MCAP), played back by the node as
  // recorded: no frame source, no matching (see camera_node.h).
  kMcap,
};

// Everything the camera service computes with. Only the section of
// 'source_type' is used; rate_hz and loop override the ones in that section.
struct CameraOptions {
  double rate_hz = 15.0;  // [Hz] frame rate; also the time step of files and scenes
  bool loop = true;       // finite sources start again at their end

  SourceType source_type = SourceType::kScene;
  scene::SceneOptions scene;
  SceneSourceOptions scene_source;
  ImagePairSourceOptions files;
  VideoSourceOptions video;
  DisparityReplayOptions replay;
  mcap::ReplayOptions mcap;  // kMcap; rate_hz and loop do not apply (it has its own)

  // For kScene the geometry is the scene's camera and no calibration may be
  // given (the scene renders rectified pairs).
  DisparityPipelineOptions pipeline;
};

// The first broken rule across the sections in use. Keys are dotted paths as
// in the configuration file ("source.files.rate_hz", "matcher.block_size").
std::optional<OptionProblem> FindCameraOptionsProblem(const CameraOptions& options);

// True for the source types CreateFrameSource opens through MediaSources
// (files, video, replay); the scene is built in, and mcap needs neither.
bool NeedsMediaSources(SourceType type);

// True for the source type the node plays itself, with no frame source.
bool IsRecordingPlayback(SourceType type);

// Opens the configured source. 'media' opens the file and device sources; it
// may be null when the options select the scene. Throws SourceError (missing
// device or file, or a file or device source without 'media') and
// std::invalid_argument (bad options, or kMcap, which has no frame source).
std::unique_ptr<FrameSource> CreateFrameSource(const CameraOptions& options,
                                               const MediaSources* media);

// The configured source followed by rectification and matching; 'media' as
// for CreateFrameSource.
std::unique_ptr<DisparityPipeline> CreateDisparityPipeline(const CameraOptions& options,
                                                           const MediaSources* media);

// The matching options CreateDisparityPipeline uses: a scene source brings
// its own rectified camera and needs no calibration. For callers that wrap
// the source before building the pipeline themselves.
DisparityPipelineOptions PipelineOptionsFor(const CameraOptions& options);

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_CAMERA_CORE_H_
