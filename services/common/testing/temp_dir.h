#ifndef XHMAP_TESTING_TEMP_DIR_H_
#define XHMAP_TESTING_TEMP_DIR_H_

#include <filesystem>
#include <string>

namespace xhmap::testing {

// A fresh empty folder below 'parent' (the system temp folder unless given),
// named xhmap_<tag>_<unique suffix>, removed with its contents when the
// object goes away. Throws std::runtime_error when the folder cannot be made.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  TempDir(const std::string& tag, const std::filesystem::path& parent);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // Path of 'relative' inside the folder (nothing is created).
  std::string File(const std::string& relative) const;

  // Writes 'content' to 'relative' (creating its folders) and returns its
  // path.
  std::string Write(const std::string& relative, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

}  // namespace xhmap::testing

#endif  // XHMAP_TESTING_TEMP_DIR_H_
