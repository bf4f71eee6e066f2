#ifndef XHMAP_STEREO_OPTION_PROBLEM_H_
#define XHMAP_STEREO_OPTION_PROBLEM_H_

#include <optional>
#include <string>

namespace xhmap::stereo {

// A broken rule in an options struct. 'key' is the field name, which is also
// the configuration key, so the YAML layer can report it with its path.
struct OptionProblem {
  std::string key;
  std::string problem;

  std::string ToString() const { return key + ": " + problem; }
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_OPTION_PROBLEM_H_
