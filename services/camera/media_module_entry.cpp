// The entry point of the camera's media module (target xhmap_camera_media).
#include "services/camera/media_module.h"
#include "services/camera/stereo/linked_media_sources.h"

extern "C" __attribute__((visibility("default"))) const xhmap::stereo::MediaSources*
xhmap_camera_media_sources(const xhmap::camera::MediaModuleAbi* abi) {
  if (abi == nullptr || !(*abi == xhmap::camera::kMediaModuleAbi)) return nullptr;
  return &xhmap::stereo::LinkedMediaSources();
}

namespace {

// The entry point has the type the loader calls it through.
[[maybe_unused]] constexpr xhmap::camera::MediaModuleEntry kEntry = &xhmap_camera_media_sources;

}  // namespace
