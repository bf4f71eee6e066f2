#include "services/camera/media_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <system_error>

namespace xhmap::camera {
namespace {

std::filesystem::path ExecutableFolder() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) {
    throw MediaModuleError("cannot locate the running program (/proc/self/exe: " + error.message() +
                           "), so not its media module either");
  }
  return exe.parent_path();
}

std::string LoaderError() {
  const char* reason = dlerror();
  return reason != nullptr ? reason : "unknown reason";
}

}  // namespace

std::vector<std::string> MediaModuleCandidates() {
  const std::filesystem::path folder = ExecutableFolder();
  return {(folder / XHMAP_CAMERA_MEDIA_MODULE_NAME).string(),
          (folder / XHMAP_CAMERA_MEDIA_MODULE_INSTALL_DIR / XHMAP_CAMERA_MEDIA_MODULE_NAME)
              .lexically_normal()
              .string()};
}

const stereo::MediaSources& LoadMediaModule(const std::string& path) {
  // RTLD_LOCAL: the module's own copies of shared code stay private to it.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw MediaModuleError("cannot load the media module " + path + ": " + LoaderError());
  }
  dlerror();
  void* symbol = dlsym(handle, kMediaModuleEntryName);
  if (symbol == nullptr) {
    const std::string reason = LoaderError();
    dlclose(handle);
    throw MediaModuleError(path + " is not the camera's media module (no " + kMediaModuleEntryName +
                           ": " + reason + ")");
  }
  const auto entry = reinterpret_cast<MediaModuleEntry>(symbol);
  const stereo::MediaSources* sources = entry(&kMediaModuleAbi);
  if (sources == nullptr) {
    dlclose(handle);
    throw MediaModuleError("the media module " + path +
                           " was built from another version of xhmap-camera; rebuild both");
  }
  // The handle stays open: sources made by the module run its code until the
  // process ends.
  return *sources;
}

const stereo::MediaSources& LoadMediaModule() {
  static std::mutex mutex;
  static const stereo::MediaSources* loaded = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded != nullptr) return *loaded;
  const std::vector<std::string> candidates = MediaModuleCandidates();
  for (const std::string& candidate : candidates) {
    std::error_code error;
    if (std::filesystem::exists(candidate, error)) {
      loaded = &LoadMediaModule(candidate);
      return *loaded;
    }
  }
  std::string tried;
  for (const std::string& candidate : candidates) tried += (tried.empty() ? "" : ", ") + candidate;
  throw MediaModuleError("image files, video devices and disparity replay need the media module " +
                         std::string(XHMAP_CAMERA_MEDIA_MODULE_NAME) +
                         ", which is not installed (looked for " + tried + ")");
}

}  // namespace xhmap::camera
