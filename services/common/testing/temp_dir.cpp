#include "services/common/testing/temp_dir.h"

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace xhmap::testing {

TempDir::TempDir(const std::string& tag) : TempDir(tag, std::filesystem::temp_directory_path()) {}

TempDir::TempDir(const std::string& tag, const std::filesystem::path& parent) {
  // mkdtemp creates the folder atomically, so concurrent tests never share
  // one.
  const std::string pattern = (parent / ("xhmap_" + tag + "_XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (::mkdtemp(name.data()) == nullptr) {
    throw std::runtime_error("cannot make a temporary folder " + pattern + ": " +
                             std::strerror(errno));
  }
  path_ = name.data();
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::string TempDir::File(const std::string& relative) const { return (path_ / relative).string(); }

std::string TempDir::Write(const std::string& relative, const std::string& content) const {
  const std::filesystem::path file = path_ / relative;
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << content;
  return file.string();
}

}  // namespace xhmap::testing
