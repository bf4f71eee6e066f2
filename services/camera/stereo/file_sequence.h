#ifndef XHMAP_STEREO_FILE_SEQUENCE_H_
#define XHMAP_STEREO_FILE_SEQUENCE_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace xhmap::stereo {

// A file name with one printf-style integer field: "left_%06d.png". Accepts
// %d, %i, %u with an optional 0 flag and width, and %% for a literal '%'.
class NumberedPattern {
 public:
  // Throws std::invalid_argument unless the pattern has exactly one field.
  explicit NumberedPattern(std::string pattern);

  // The name of file 'index' (>= 0).
  std::string Format(long long index) const;

  const std::string& pattern() const { return pattern_; }

 private:
  std::string pattern_;
  std::string prefix_;
  std::string suffix_;
  int width_ = 0;
  bool zero_pad_ = false;
};

// True when 'text' holds a glob wildcard (*, ? or [).
bool HasWildcard(const std::string& text);

// Files matching a glob (wildcards in the file name part), sorted by name.
// Throws SourceError when the folder cannot be read or nothing matches.
std::vector<std::string> ExpandGlob(const std::string& pattern);

// Where a sequence of files comes from: a numbered pattern counted up from
// 'start_index' until the first missing file, or a list in which each entry
// is a path or a glob (each glob expanded and sorted by name, entries kept in
// the given order).
struct FileSequenceSpec {
  std::string pattern;  // used when not empty
  int start_index = 0;
  std::vector<std::string> files;
};

// A resolved sequence of file paths.
class FileSequence {
 public:
  // Throws std::invalid_argument for a bad spec (both or neither of pattern
  // and files given, bad pattern) and SourceError for a glob without match.
  explicit FileSequence(const FileSequenceSpec& spec);

  // Path of file 'i' (from 0), or nothing past the end. For a pattern the end
  // is the first index whose file does not exist.
  std::optional<std::string> Path(std::size_t i) const;

  // For log lines: the pattern, or the first file and the count.
  std::string Describe() const;

  // Number of files of a list; nothing for a pattern (open-ended).
  std::optional<std::size_t> size() const;

 private:
  std::optional<NumberedPattern> pattern_;
  int start_index_ = 0;
  std::vector<std::string> files_;
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_FILE_SEQUENCE_H_
