#ifndef XHMAP_STEREO_SCENE_SOURCE_H_
#define XHMAP_STEREO_SCENE_SOURCE_H_

#include <optional>
#include <string>

#include "services/camera/scene/scene.h"
#include "services/camera/stereo/frame_source.h"
#include "services/camera/stereo/option_problem.h"

namespace xhmap::stereo {

enum class SceneSourceMode {
  kStereoPair,   // textured left/right images, to be matched like a real camera's
  kGroundTruth,  // the scene's exact disparity (plus its configured noise), no matching
};

struct SceneSourceOptions {
  SceneSourceMode mode = SceneSourceMode::kStereoPair;
  double rate_hz = 15.0;      // [Hz] frame i shows the scene at t = start_time_s + i / rate_hz
  double start_time_s = 0.0;  // [s]
  int num_frames = 0;         // frames before the end (or the restart); 0 = endless
  bool loop = true;           // with num_frames > 0: start again at start_time_s
};

// Keys: "rate_hz" (positive), "num_frames" (>= 0), "start_time_s" (finite).
std::optional<OptionProblem> FindSceneSourceOptionsProblem(const SceneSourceOptions& o);

// Renders a synthetic scene: the default source, needing no hardware. Frame
// time_s keeps increasing when the scene loops; the scene itself is shown
// again from start_time_s.
class SceneSource : public FrameSource {
 public:
  // Throws std::invalid_argument for bad options.
  SceneSource(scene::SceneOptions scene, const SceneSourceOptions& options);

  bool Next(StereoFrame* frame) override;
  std::string Describe() const override;

  const scene::Scene& scene() const { return scene_; }

  // The last rendered frame with its labels and ground truth (empty before
  // the first Next()).
  const scene::Frame& last_render() const { return last_render_; }

 private:
  scene::Scene scene_;
  SceneSourceOptions options_;
  scene::Frame last_render_;
  std::int64_t index_ = 0;
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_SCENE_SOURCE_H_
