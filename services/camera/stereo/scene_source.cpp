#include "services/camera/stereo/scene_source.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace xhmap::stereo {
namespace {

const SceneSourceOptions& Checked(const SceneSourceOptions& o) {
  if (const auto problem = FindSceneSourceOptionsProblem(o)) {
    throw std::invalid_argument("scene source option " + problem->ToString());
  }
  return o;
}

}  // namespace

std::optional<OptionProblem> FindSceneSourceOptionsProblem(const SceneSourceOptions& o) {
  if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz)) {
    return OptionProblem{"rate_hz", "got " + std::to_string(o.rate_hz) + ", expected > 0"};
  }
  if (o.num_frames < 0) {
    return OptionProblem{"num_frames",
                         "got " + std::to_string(o.num_frames) + ", expected >= 0 (0 = endless)"};
  }
  if (!std::isfinite(o.start_time_s)) {
    return OptionProblem{"start_time_s", "expected a finite time"};
  }
  return std::nullopt;
}

SceneSource::SceneSource(scene::SceneOptions scene, const SceneSourceOptions& options)
    : scene_(std::move(scene)), options_(Checked(options)) {}

bool SceneSource::Next(StereoFrame* frame) {
  std::int64_t shown = index_;
  if (options_.num_frames > 0 && index_ >= options_.num_frames) {
    if (!options_.loop) return false;
    shown = index_ % options_.num_frames;
  }
  const bool pair = options_.mode == SceneSourceMode::kStereoPair;
  const double scene_time_s = options_.start_time_s + static_cast<double>(shown) / options_.rate_hz;
  last_render_ = scene_.Render(scene_time_s, pair);
  frame->index = index_;
  frame->time_s = static_cast<double>(index_) / options_.rate_hz;
  if (pair) {
    frame->left = last_render_.left;
    frame->right = last_render_.right;
    frame->disparity.release();
  } else {
    frame->left.release();
    frame->right.release();
    frame->disparity = last_render_.disparity;
  }
  ++index_;
  return true;
}

std::string SceneSource::Describe() const {
  const auto& c = scene_.options().camera;
  return std::string("synthetic scene (") +
         (options_.mode == SceneSourceMode::kStereoPair ? "stereo pair" : "ground truth") + ", " +
         std::to_string(c.width) + "x" + std::to_string(c.height) + ", " +
         std::to_string(scene_.options().boxes.size() + scene_.options().cylinders.size()) +
         " obstacles)";
}

}  // namespace xhmap::stereo
