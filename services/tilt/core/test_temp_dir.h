#ifndef XHMAP_TILT_TEST_TEMP_DIR_H_
#define XHMAP_TILT_TEST_TEMP_DIR_H_

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace xhmap::tilt {

// A fresh folder below the system temp folder, removed with its contents
// when the object goes away. For tests only.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    std::random_device random;
    path_ = std::filesystem::temp_directory_path() /
            ("xhmap_" + tag + "_" + std::to_string(random()) + std::to_string(random()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // Writes 'content' to 'relative' (creating folders) and returns its path.
  std::string Write(const std::string& relative, const std::string& content) const {
    const std::filesystem::path file = path_ / relative;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << content;
    return file.string();
  }

 private:
  std::filesystem::path path_;
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_TEST_TEMP_DIR_H_
