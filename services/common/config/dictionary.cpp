#include "services/common/config/dictionary.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include <yaml-cpp/yaml.h>

namespace xhmap::config {
namespace {

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Null:
      return "nothing";
    default:
      return "an undefined value";
  }
}

// ":line:column" of a mark, 1-based; "" when yaml-cpp gives none.
std::string Where(const YAML::Mark& mark) {
  if (mark.is_null()) return "";
  return ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// A short flow-style rendering of 'node' for messages. Bounded in depth and
// length, so a self-referring alias cannot make it loop.
void AppendPreview(const YAML::Node& node, int depth, std::string* out) {
  constexpr std::size_t kMaxItems = 4;
  if (out->size() > 60) return;
  if (node.IsScalar()) {
    *out += node.Scalar();
  } else if (node.IsNull()) {
    *out += "~";
  } else if (node.IsSequence() || node.IsMap()) {
    const bool map = node.IsMap();
    *out += map ? "{" : "[";
    std::size_t items = 0;
    for (auto it = node.begin(); it != node.end(); ++it, ++items) {
      if (items > 0) *out += ", ";
      if (items == kMaxItems || depth >= 2) {
        *out += "...";
        break;
      }
      if (map) {
        AppendPreview(it->first, depth + 1, out);
        *out += ": ";
        AppendPreview(it->second, depth + 1, out);
      } else {
        AppendPreview(*it, depth + 1, out);
      }
    }
    *out += map ? "}" : "]";
  }
}

std::string Preview(const YAML::Node& node) {
  std::string text;
  AppendPreview(node, 0, &text);
  return text.size() > 64 ? text.substr(0, 61) + "..." : text;
}

// A key path for messages: long ones (deep nesting) keep their start.
std::string ShortPath(const std::string& path) {
  if (path.empty()) return "(top level)";
  return path.size() > 80 ? path.substr(0, 77) + "..." : path;
}

// Refuses what the key paths and lookups cannot represent: keys that are not
// non-empty strings, keys holding the path separators, the same key twice in
// one mapping, nesting deeper than Dictionary::kMaxDepth and more than
// Dictionary::kMaxValues values. Iterative, so neither deep nesting nor a
// self-referring alias can exhaust the stack.
void CheckStructure(const YAML::Node& root, const std::string& source) {
  // The lists and mappings above a value, to tell a cycle from deep nesting.
  struct Ancestor {
    YAML::Node node;
    std::shared_ptr<const Ancestor> parent;
  };
  struct Pending {
    YAML::Node node;
    std::string path;
    int depth;
    std::shared_ptr<const Ancestor> parent;
  };
  const auto fail = [&source](const YAML::Node& at, const std::string& path,
                              const std::string& problem) {
    return ConfigError(source + Where(at.Mark()) + ": " + ShortPath(path) + ": " + problem);
  };
  std::vector<Pending> pending;
  pending.push_back({root, "", 0, nullptr});
  std::size_t values = 0;
  while (!pending.empty()) {
    Pending p = std::move(pending.back());
    pending.pop_back();
    if (p.depth > 0 && ++values > Dictionary::kMaxValues) {
      throw fail(p.node, p.path,
                 "more than " + std::to_string(Dictionary::kMaxValues) +
                     " values (an alias counts each time it is used); expected a smaller file");
    }
    if (p.depth > Dictionary::kMaxDepth) {
      throw fail(p.node, p.path,
                 "nested deeper than " + std::to_string(Dictionary::kMaxDepth) + " levels");
    }
    if (!p.node.IsSequence() && !p.node.IsMap()) continue;
    for (const Ancestor* a = p.parent.get(); a != nullptr; a = a->parent.get()) {
      if (a->node.is(p.node)) {
        throw fail(p.node, p.path,
                   "an alias used inside the list or mapping it names (a cycle), expected a tree");
      }
    }
    const auto self = std::make_shared<const Ancestor>(Ancestor{p.node, p.parent});
    std::vector<Pending> children;
    if (p.node.IsSequence()) {
      for (const auto& item : p.node) {
        children.push_back(
            {item, p.path + "[" + std::to_string(children.size()) + "]", p.depth + 1, self});
      }
    } else if (p.node.IsMap()) {
      std::map<std::string, int> first_line;
      for (const auto& kv : p.node) {
        const YAML::Node& key = kv.first;
        if (!key.IsScalar()) {
          const std::string what = key.IsSequence() ? "the list " + Preview(key)
                                   : key.IsMap()    ? "the mapping " + Preview(key)
                                                    : std::string("nothing");
          throw fail(key, p.path, "got " + what + " as a key, expected a string");
        }
        const std::string& name = key.Scalar();
        const std::string child = Join(p.path, name);
        if (name.empty()) throw fail(key, child, "an empty key, expected a non-empty string");
        const std::size_t separator = name.find_first_of(".[]");
        if (separator != std::string::npos) {
          throw fail(key, child,
                     "the key '" + name + "' contains '" + name[separator] +
                         "', which key paths use (levels joined with '.', list items as [i]); "
                         "expected a plain name (write nested mappings instead)");
        }
        const auto [it, inserted] = first_line.emplace(name, key.Mark().line + 1);
        if (!inserted) {
          throw fail(key, child,
                     "duplicate key (first given at line " + std::to_string(it->second) + ")");
        }
        children.push_back({kv.second, child, p.depth + 1, self});
      }
    }
    // Reversed, so the first child is checked first and errors come in file order.
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      pending.push_back(std::move(*it));
    }
  }
}

template <typename T>
std::string RangeText(const Range<T>& r) {
  std::ostringstream s;
  const bool has_min = r.min != std::numeric_limits<T>::lowest();
  const bool has_max = r.max != std::numeric_limits<T>::max();
  if (has_min && has_max) {
    s << " in [" << r.min << ", " << r.max << "]";
  } else if (has_min) {
    s << " >= " << r.min;
  } else if (has_max) {
    s << " <= " << r.max;
  }
  return s.str();
}

}  // namespace

struct Dictionary::Impl {
  YAML::Node node;
  std::string path;
  std::string source;
  std::shared_ptr<std::set<std::string>> used;

  // A view of 'child' at 'key' below this one. (A YAML::Node assignment
  // would write through to the shared document, so the node is reset.)
  std::shared_ptr<Impl> Child(const YAML::Node& child, const std::string& key) const {
    auto impl = std::make_shared<Impl>();
    impl->node.reset(child);
    impl->path = Join(path, key);
    impl->source = source;
    impl->used = used;
    return impl;
  }

  ConfigError Fail(const std::string& key, const std::string& problem) const {
    return ConfigError(source + ": " + Join(path, key) + ": " + problem);
  }

  // The value at 'key', or an invalid node. Looks up through a const node:
  // the non-const operator[] would add the key to the document.
  YAML::Node Find(const std::string& key) const {
    const YAML::Node& map = node;
    return map[key];
  }

  // Returns the value of a present key and records that it was asked for.
  YAML::Node Take(const std::string& key) const {
    used->insert(Join(path, key));
    return Find(key);
  }

  YAML::Node TakeRequired(const std::string& key) const {
    if (!Find(key)) throw Fail(key, "missing (required)");
    return Take(key);
  }

  // Runs 'read' and turns any yaml-cpp exception into a ConfigError with the
  // file, the position and the key path.
  template <typename F>
  auto Guarded(const std::string& key, F&& read) const -> decltype(read()) {
    try {
      return read();
    } catch (const YAML::Exception& e) {
      throw ConfigError(source + Where(e.mark) + ": " + ShortPath(Join(path, key)) + ": " + e.msg);
    }
  }

  double AsDouble(const std::string& key, const YAML::Node& v, const Range<double>& r) const {
    double x = 0.0;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, x) || !std::isfinite(x)) {
      throw Fail(key, "got " + Describe(v) + ", expected a finite number" + RangeText(r));
    }
    if (!r.Contains(x)) {
      throw Fail(key, "got " + v.Scalar() + ", expected a number" + RangeText(r));
    }
    return x;
  }

  int AsInt(const std::string& key, const YAML::Node& v, const Range<int>& r) const {
    long long x = 0;
    if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x)) {
      throw Fail(key, "got " + Describe(v) + ", expected an integer" + RangeText(r));
    }
    if (x < r.min || x > r.max) {
      throw Fail(key, "got " + v.Scalar() + ", expected an integer" + RangeText(r));
    }
    return static_cast<int>(x);
  }

  bool AsBool(const std::string& key, const YAML::Node& v) const {
    bool x = false;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, x)) {
      throw Fail(key, "got " + Describe(v) + ", expected true or false");
    }
    return x;
  }

  std::string AsString(const std::string& key, const YAML::Node& v) const {
    if (!v.IsScalar()) throw Fail(key, "got " + Describe(v) + ", expected a string");
    return v.Scalar();
  }

  void CollectUnused(const YAML::Node& n, const std::string& at,
                     std::vector<std::string>& unused) const {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string child = Join(at, kv.first.Scalar());
        if (!used->count(child)) {
          unused.push_back(child);
        } else {
          CollectUnused(kv.second, child, unused);
        }
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) {
        CollectUnused(n[i], at + "[" + std::to_string(i) + "]", unused);
      }
    }
  }
};

Dictionary::Dictionary(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
Dictionary::Dictionary(const Dictionary&) = default;
Dictionary& Dictionary::operator=(const Dictionary&) = default;
Dictionary::Dictionary(Dictionary&&) noexcept = default;
Dictionary& Dictionary::operator=(Dictionary&&) noexcept = default;
Dictionary::~Dictionary() = default;

Dictionary Dictionary::LoadString(const std::string& yaml, const std::string& source) {
  auto impl = std::make_shared<Impl>();
  impl->source = source;
  impl->used = std::make_shared<std::set<std::string>>();
  try {
    impl->node = YAML::Load(yaml);
    if (impl->node.IsNull()) impl->node = YAML::Node(YAML::NodeType::Map);
    if (!impl->node.IsMap()) {
      throw ConfigError(source + ": the top level must be a mapping of keys to values, got " +
                        Describe(impl->node));
    }
    CheckStructure(impl->node, source);
  } catch (const YAML::Exception& e) {
    // Parse errors, and yaml-cpp's own nesting limit.
    throw ConfigError(source + Where(e.mark) + ": not valid YAML: " + e.msg);
  }
  return Dictionary(std::move(impl));
}

Dictionary Dictionary::LoadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot be read");
  // Read at most one byte past the limit: a huge file or an endless stream
  // is refused without being held in memory.
  std::string text(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ConfigError(path + ": cannot be read");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes) {
    std::error_code error;
    const auto bytes = std::filesystem::file_size(path, error);
    throw ConfigError(
        path + ": is " +
        (error ? "more than " + std::to_string(kMaxFileBytes) : std::to_string(bytes)) +
        " bytes, expected at most " + std::to_string(kMaxFileBytes) + " for a configuration file");
  }
  // Parsed from the text as it is, so positions in messages are the file's.
  return LoadString(text, path);
}

bool Dictionary::Has(const std::string& key) const {
  return impl_->Guarded(key, [&] { return bool(impl_->Find(key)); });
}

std::vector<std::string> Dictionary::Keys() const {
  return impl_->Guarded("", [&] {
    std::vector<std::string> keys;
    // CheckStructure made every key a string.
    for (const auto& kv : impl_->node) keys.push_back(kv.first.Scalar());
    return keys;
  });
}

double Dictionary::GetDouble(const std::string& key, Range<double> range) const {
  return impl_->Guarded(key, [&] { return impl_->AsDouble(key, impl_->TakeRequired(key), range); });
}
int Dictionary::GetInt(const std::string& key, Range<int> range) const {
  return impl_->Guarded(key, [&] { return impl_->AsInt(key, impl_->TakeRequired(key), range); });
}
bool Dictionary::GetBool(const std::string& key) const {
  return impl_->Guarded(key, [&] { return impl_->AsBool(key, impl_->TakeRequired(key)); });
}
std::string Dictionary::GetString(const std::string& key) const {
  return impl_->Guarded(key, [&] { return impl_->AsString(key, impl_->TakeRequired(key)); });
}

double Dictionary::GetDouble(const std::string& key, double fallback, Range<double> range) const {
  return Has(key) ? GetDouble(key, range) : fallback;
}
int Dictionary::GetInt(const std::string& key, int fallback, Range<int> range) const {
  return Has(key) ? GetInt(key, range) : fallback;
}
bool Dictionary::GetBool(const std::string& key, bool fallback) const {
  return Has(key) ? GetBool(key) : fallback;
}
std::string Dictionary::GetString(const std::string& key, const std::string& fallback) const {
  return Has(key) ? GetString(key) : fallback;
}

std::string Dictionary::GetChoice(const std::string& key,
                                  const std::vector<std::string>& choices) const {
  const std::string value = GetString(key);
  for (const auto& c : choices) {
    if (c == value) return value;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw impl_->Fail(key, "got '" + value + "', expected one of: " + list);
}

std::string Dictionary::GetChoice(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& choices) const {
  return Has(key) ? GetChoice(key, choices) : fallback;
}

std::vector<double> Dictionary::GetDoubleList(const std::string& key, std::size_t size,
                                              Range<double> range) const {
  return impl_->Guarded(key, [&] {
    const YAML::Node v = impl_->TakeRequired(key);
    if (!v.IsSequence()) {
      throw impl_->Fail(key, "got " + Describe(v) + ", expected a list of numbers");
    }
    if (size != 0 && v.size() != size) {
      throw impl_->Fail(
          key, "got " + std::to_string(v.size()) + " numbers, expected " + std::to_string(size));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.push_back(impl_->AsDouble(key + "[" + std::to_string(i) + "]", v[i], range));
    }
    return out;
  });
}

Dictionary Dictionary::GetDictionary(const std::string& key) const {
  return impl_->Guarded(key, [&] {
    const YAML::Node v = impl_->TakeRequired(key);
    if (!v.IsMap() && !v.IsNull()) {
      throw impl_->Fail(key, "got " + Describe(v) + ", expected a mapping");
    }
    return Dictionary(impl_->Child(v.IsNull() ? YAML::Node(YAML::NodeType::Map) : v, key));
  });
}

std::optional<Dictionary> Dictionary::GetOptionalDictionary(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return GetDictionary(key);
}

std::vector<Dictionary> Dictionary::GetDictionaryList(const std::string& key) const {
  return impl_->Guarded(key, [&] {
    const YAML::Node v = impl_->TakeRequired(key);
    if (!v.IsSequence()) {
      throw impl_->Fail(key, "got " + Describe(v) + ", expected a list of mappings");
    }
    std::vector<Dictionary> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string item = key + "[" + std::to_string(i) + "]";
      if (!v[i].IsMap()) {
        throw impl_->Fail(item, "got " + Describe(v[i]) + ", expected a mapping");
      }
      // The list itself is used; its items' keys are checked one by one.
      out.push_back(Dictionary(impl_->Child(v[i], item)));
    }
    return out;
  });
}

void Dictionary::MarkAllUsed() const {
  impl_->Guarded("", [&] {
    std::vector<std::string> all;
    // Temporarily collect everything below as if unused, then mark it.
    impl_->CollectUnused(impl_->node, impl_->path, all);
    while (!all.empty()) {
      for (const auto& k : all) impl_->used->insert(k);
      all.clear();
      impl_->CollectUnused(impl_->node, impl_->path, all);
    }
  });
}

void Dictionary::CheckAllKeysUsed() const {
  std::vector<std::string> unused;
  impl_->Guarded("", [&] { impl_->CollectUnused(impl_->node, impl_->path, unused); });
  if (!unused.empty()) {
    std::string list;
    for (const auto& k : unused) list += (list.empty() ? "" : ", ") + k;
    throw ConfigError(impl_->source + ": " + unused.front() +
                      ": unknown key (not an option here); unknown: " + list);
  }
}

const std::string& Dictionary::path() const { return impl_->path; }
const std::string& Dictionary::source() const { return impl_->source; }

ConfigError Dictionary::Error(const std::string& key, const std::string& problem) const {
  return impl_->Fail(key, problem);
}

}  // namespace xhmap::config
