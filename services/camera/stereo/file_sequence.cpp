#include "services/camera/stereo/file_sequence.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <opencv2/core/utility.hpp>

#include "services/camera/stereo/frame_source.h"

namespace xhmap::stereo {
namespace {

std::invalid_argument BadPattern(const std::string& pattern, const std::string& problem) {
  return std::invalid_argument("file pattern '" + pattern + "': " + problem);
}

}  // namespace

NumberedPattern::NumberedPattern(std::string pattern) : pattern_(std::move(pattern)) {
  bool have_field = false;
  std::string* out = &prefix_;
  for (std::size_t i = 0; i < pattern_.size(); ++i) {
    const char c = pattern_[i];
    if (c != '%') {
      out->push_back(c);
      continue;
    }
    if (i + 1 < pattern_.size() && pattern_[i + 1] == '%') {
      out->push_back('%');
      ++i;
      continue;
    }
    if (have_field) throw BadPattern(pattern_, "more than one % field (write %% for '%')");
    std::size_t j = i + 1;
    if (j < pattern_.size() && pattern_[j] == '0') {
      zero_pad_ = true;
      ++j;
    }
    int width = 0;
    while (j < pattern_.size() && pattern_[j] >= '0' && pattern_[j] <= '9') {
      width = width * 10 + (pattern_[j] - '0');
      if (width > 64) throw BadPattern(pattern_, "field width above 64");
      ++j;
    }
    if (j >= pattern_.size() || (pattern_[j] != 'd' && pattern_[j] != 'i' && pattern_[j] != 'u')) {
      throw BadPattern(pattern_, "expected an integer field such as %d or %06d");
    }
    width_ = width;
    have_field = true;
    out = &suffix_;
    i = j;
  }
  if (!have_field) throw BadPattern(pattern_, "no integer field (such as %06d)");
}

std::string NumberedPattern::Format(long long index) const {
  std::string number = std::to_string(index);
  if (static_cast<int>(number.size()) < width_) {
    number.insert(0, static_cast<std::size_t>(width_) - number.size(), zero_pad_ ? '0' : ' ');
  }
  return prefix_ + number + suffix_;
}

bool HasWildcard(const std::string& text) { return text.find_first_of("*?[") != std::string::npos; }

std::vector<std::string> ExpandGlob(const std::string& pattern) {
  std::vector<cv::String> found;
  try {
    cv::glob(pattern, found, false);
  } catch (const cv::Exception& e) {
    throw SourceError("'" + pattern + "': cannot list the folder: " + e.err);
  }
  if (found.empty()) throw SourceError("'" + pattern + "': no file matches");
  std::vector<std::string> files(found.begin(), found.end());
  std::sort(files.begin(), files.end());
  return files;
}

FileSequence::FileSequence(const FileSequenceSpec& spec) : start_index_(spec.start_index) {
  if (spec.pattern.empty() == spec.files.empty()) {
    throw std::invalid_argument("a file sequence needs either a pattern or a list of files");
  }
  if (spec.start_index < 0) {
    throw std::invalid_argument("file sequence start_index must be >= 0, got " +
                                std::to_string(spec.start_index));
  }
  if (!spec.pattern.empty()) {
    pattern_.emplace(spec.pattern);
    return;
  }
  for (const auto& entry : spec.files) {
    if (HasWildcard(entry)) {
      const auto expanded = ExpandGlob(entry);
      files_.insert(files_.end(), expanded.begin(), expanded.end());
    } else {
      files_.push_back(entry);
    }
  }
}

std::optional<std::string> FileSequence::Path(std::size_t i) const {
  if (pattern_) {
    std::string path = pattern_->Format(start_index_ + static_cast<long long>(i));
    std::error_code error;
    if (!std::filesystem::exists(path, error)) return std::nullopt;
    return path;
  }
  if (i >= files_.size()) return std::nullopt;
  return files_[i];
}

std::string FileSequence::Describe() const {
  if (pattern_) return pattern_->pattern() + " from " + std::to_string(start_index_);
  return files_.front() + " (" + std::to_string(files_.size()) + " files)";
}

std::optional<std::size_t> FileSequence::size() const {
  if (pattern_) return std::nullopt;
  return files_.size();
}

}  // namespace xhmap::stereo
