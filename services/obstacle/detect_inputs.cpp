#include "services/obstacle/detect_inputs.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace xhmap::obstacle {

namespace fs = std::filesystem;

namespace {

std::string LowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

InputKind KindOfInput(const std::string& path) {
  const std::string ext = LowerExtension(path);
  if (ext == ".png" || ext == ".pgm" || ext == ".pfm") return InputKind::kDisparityFile;
  if (ext == ".mcap") return InputKind::kMcap;
  throw std::invalid_argument(path + ": unknown input type '" + ext +
                              "' (expected .png, .pgm, .pfm or .mcap)");
}

bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (IsDigit(a[i]) && IsDigit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && IsDigit(a[ie])) ++ie;
      while (je < b.size() && IsDigit(b[je])) ++je;
      // Compare the runs as numbers without converting (they may be long):
      // leading zeros off, then the longer is larger, then digit by digit.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int order = a.compare(is, ie - is, b, js, je - js);
      if (order != 0) return order < 0;
      if (ie - i != je - j) return ie - i < je - j;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) {
      return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
    }
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::vector<std::string> ExpandInputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> out;
  std::string mcap;
  for (const std::string& input : inputs) {
    std::error_code error;
    const fs::file_status status = fs::status(input, error);
    if (!fs::exists(status)) throw std::invalid_argument(input + ": no such file or folder");
    if (fs::is_directory(status)) {
      std::vector<std::string> files;
      for (const auto& entry : fs::directory_iterator(input, error)) {
        const std::string path = entry.path().string();
        if (entry.is_regular_file() && LowerExtension(path) != ".mcap") {
          try {
            KindOfInput(path);
            files.push_back(path);
          } catch (const std::invalid_argument&) {
            // Other files in the folder (left images, notes) are not inputs.
          }
        }
      }
      if (error)
        throw std::invalid_argument(input + ": cannot list the folder: " + error.message());
      if (files.empty()) throw std::invalid_argument(input + ": no disparity files in the folder");
      std::sort(files.begin(), files.end(), NaturalLess);
      out.insert(out.end(), files.begin(), files.end());
      continue;
    }
    if (KindOfInput(input) == InputKind::kMcap) mcap = input;
    out.push_back(input);
  }
  if (!mcap.empty() && out.size() > 1) {
    throw std::invalid_argument(mcap + ": an MCAP recording is the only input of a run");
  }
  return out;
}

}  // namespace xhmap::obstacle
