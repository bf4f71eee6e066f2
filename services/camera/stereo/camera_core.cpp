#include "services/camera/stereo/camera_core.h"

#include <cmath>
#include <stdexcept>

namespace xhmap::stereo {
namespace {

std::optional<OptionProblem> Prefixed(const std::string& prefix,
                                      std::optional<OptionProblem> problem) {
  if (problem) problem->key = prefix + problem->key;
  return problem;
}

// The section of the chosen source with the shared rate and loop applied
// (a video device keeps its own pace, so it takes only loop).
template <typename Section>
Section WithRateAndLoop(Section s, const CameraOptions& o) {
  s.rate_hz = o.rate_hz;
  s.loop = o.loop;
  return s;
}
SceneSourceOptions SceneSection(const CameraOptions& o) {
  return WithRateAndLoop(o.scene_source, o);
}
ImagePairSourceOptions FilesSection(const CameraOptions& o) { return WithRateAndLoop(o.files, o); }
VideoSourceOptions VideoSection(const CameraOptions& o) {
  VideoSourceOptions s = o.video;
  s.loop = o.loop;
  return s;
}
DisparityReplayOptions ReplaySection(const CameraOptions& o) {
  return WithRateAndLoop(o.replay, o);
}

}  // namespace

DisparityPipelineOptions PipelineOptionsFor(const CameraOptions& o) {
  DisparityPipelineOptions p = o.pipeline;
  if (o.source_type == SourceType::kScene) {
    p.camera = o.scene.camera;
    p.calibration.reset();
  }
  return p;
}

std::optional<OptionProblem> FindCameraOptionsProblem(const CameraOptions& o) {
  if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz)) {
    return OptionProblem{"rate_hz", "got " + std::to_string(o.rate_hz) + ", expected > 0"};
  }
  switch (o.source_type) {
    case SourceType::kScene:
      if (o.pipeline.calibration) {
        return OptionProblem{"calibration",
                             "a scene renders rectified pairs: remove the calibration"};
      }
      if (auto p = Prefixed("source.scene.", FindSceneSourceOptionsProblem(SceneSection(o)))) {
        return p;
      }
      break;
    case SourceType::kFiles:
      if (auto p = Prefixed("source.files.", FindImagePairSourceOptionsProblem(FilesSection(o)))) {
        return p;
      }
      break;
    case SourceType::kVideo:
      if (auto p = Prefixed("source.video.", FindVideoSourceOptionsProblem(VideoSection(o)))) {
        return p;
      }
      break;
    case SourceType::kReplay:
      if (o.pipeline.calibration) {
        return OptionProblem{"calibration",
                             "replayed disparities are already rectified: remove "
                             "the calibration and give the camera"};
      }
      if (auto p =
              Prefixed("source.replay.", FindDisparityReplayOptionsProblem(ReplaySection(o)))) {
        return p;
      }
      break;
    case SourceType::kMcap:
      if (o.pipeline.calibration) {
        return OptionProblem{"calibration",
                             "a recording holds disparities: remove the calibration"};
      }
      if (!(o.mcap.rate >= 0.0) || !std::isfinite(o.mcap.rate)) {
        return OptionProblem{"source.mcap.rate",
                             "got " + std::to_string(o.mcap.rate) + ", expected >= 0"};
      }
      return std::nullopt;  // no matching
  }
  if (auto p = Prefixed("matcher.", FindMatcherOptionsProblem(o.pipeline.matcher))) return p;
  if (o.pipeline.calibration) {
    if (auto p = Prefixed("calibration.", FindCalibrationProblem(*o.pipeline.calibration))) {
      return p;
    }
  }
  return std::nullopt;
}

bool NeedsMediaSources(SourceType type) {
  return type != SourceType::kScene && type != SourceType::kMcap;
}

bool IsRecordingPlayback(SourceType type) { return type == SourceType::kMcap; }

std::unique_ptr<FrameSource> CreateFrameSource(const CameraOptions& o, const MediaSources* media) {
  if (const auto problem = FindCameraOptionsProblem(o)) {
    throw std::invalid_argument("camera option " + problem->ToString());
  }
  if (NeedsMediaSources(o.source_type) && media == nullptr) {
    throw SourceError(
        "source.type: image files, video devices and disparity replay are not available in "
        "this program (no media sources were given)");
  }
  switch (o.source_type) {
    case SourceType::kScene:
      return std::make_unique<SceneSource>(o.scene, SceneSection(o));
    case SourceType::kFiles:
      return media->open_image_pairs(FilesSection(o));
    case SourceType::kVideo:
      return media->open_video(VideoSection(o));
    case SourceType::kReplay:
      return media->open_disparity_replay(ReplaySection(o));
    case SourceType::kMcap:
      throw std::invalid_argument(
          "camera option source.type: a recording (mcap) is played by the node, frame by frame "
          "as recorded; it has no frame source");
  }
  throw std::invalid_argument("camera option source.type: unknown source type");
}

std::unique_ptr<DisparityPipeline> CreateDisparityPipeline(const CameraOptions& o,
                                                           const MediaSources* media) {
  return std::make_unique<DisparityPipeline>(CreateFrameSource(o, media), PipelineOptionsFor(o));
}

}  // namespace xhmap::stereo
