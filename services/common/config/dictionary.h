#ifndef XHMAP_CONFIG_DICTIONARY_H_
#define XHMAP_CONFIG_DICTIONARY_H_

#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace xhmap::config {

// A configuration file that cannot be used. The message names the file, the
// key path, the offending value and what was expected.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Closed interval of accepted values; the default accepts every finite value.
template <typename T>
struct Range {
  T min = std::numeric_limits<T>::lowest();
  T max = std::numeric_limits<T>::max();

  static Range AtLeast(T lo) { return {lo, std::numeric_limits<T>::max()}; }
  bool Contains(T v) const { return v >= min && v <= max; }
};

// A read-only view of one YAML mapping. Every Get* marks its key as used;
// CheckAllKeysUsed() on the root then refuses keys nobody asked for, so a
// misspelt option is an error instead of a silent default. Children share
// the root's bookkeeping, so one check at the end covers the whole file.
//
// This is the only place in the project that knows YAML.
class Dictionary {
 public:
  // What a file may hold, checked when it is loaded: levels of nesting below
  // the top-level mapping, values (with every alias expanded) and bytes.
  static constexpr int kMaxDepth = 64;
  static constexpr std::size_t kMaxValues = 100000;
  static constexpr std::size_t kMaxFileBytes = std::size_t{4} << 20;

  // Throws ConfigError if the file cannot be read or holds more than
  // kMaxFileBytes, is not YAML, its top level is not a mapping, or it breaks
  // a rule the key paths rely on: every key a non-empty string without '.',
  // '[' or ']', no key twice in one mapping, at most kMaxDepth levels and
  // kMaxValues values. Messages give the file, the line and column, and the
  // key path. No yaml-cpp exception leaves this class.
  static Dictionary LoadFile(const std::string& path);
  static Dictionary LoadString(const std::string& yaml, const std::string& source = "<string>");

  Dictionary(const Dictionary&);
  Dictionary& operator=(const Dictionary&);
  Dictionary(Dictionary&&) noexcept;
  Dictionary& operator=(Dictionary&&) noexcept;
  ~Dictionary();

  bool Has(const std::string& key) const;
  // Keys of this mapping in file order.
  std::vector<std::string> Keys() const;

  // Required values: a missing key is an error.
  double GetDouble(const std::string& key, Range<double> range = {}) const;
  int GetInt(const std::string& key, Range<int> range = {}) const;
  bool GetBool(const std::string& key) const;
  std::string GetString(const std::string& key) const;

  // Optional values: 'fallback' when the key is absent; a present key must
  // still be valid.
  double GetDouble(const std::string& key, double fallback, Range<double> range) const;
  int GetInt(const std::string& key, int fallback, Range<int> range) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;

  // A string that must be one of 'choices'.
  std::string GetChoice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string GetChoice(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) const;

  // A sequence of numbers; 'size' 0 accepts any length.
  std::vector<double> GetDoubleList(const std::string& key, std::size_t size = 0,
                                    Range<double> range = {}) const;

  Dictionary GetDictionary(const std::string& key) const;
  std::optional<Dictionary> GetOptionalDictionary(const std::string& key) const;
  std::vector<Dictionary> GetDictionaryList(const std::string& key) const;

  // Marks every key below this mapping as used (for sections handed on
  // verbatim, e.g. to another tool).
  void MarkAllUsed() const;

  // Throws ConfigError naming the first key that no Get* asked for.
  void CheckAllKeysUsed() const;

  // Dotted path of this mapping inside the file ("" for the root).
  const std::string& path() const;
  const std::string& source() const;

  // Builds the error for a value that parsed but breaks a rule only the
  // caller knows (e.g. "min must be below max").
  ConfigError Error(const std::string& key, const std::string& problem) const;

 private:
  struct Impl;
  explicit Dictionary(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

}  // namespace xhmap::config

#endif  // XHMAP_CONFIG_DICTIONARY_H_
