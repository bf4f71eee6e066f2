#include "services/common/config/dictionary.h"

#include <cmath>
#include <set>
#include <sstream>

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

  // Returns the value of a present key and records that it was asked for.
  YAML::Node Take(const std::string& key) const {
    used->insert(Join(path, key));
    return node[key];
  }

  YAML::Node TakeRequired(const std::string& key) const {
    if (!node[key]) throw Fail(key, "missing (required)");
    return Take(key);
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
        const std::string child = Join(at, kv.first.as<std::string>());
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
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  if (impl->node.IsNull()) impl->node = YAML::Node(YAML::NodeType::Map);
  if (!impl->node.IsMap()) {
    throw ConfigError(source + ": the top level must be a mapping of keys to values, got " +
                      Describe(impl->node));
  }
  return Dictionary(std::move(impl));
}

Dictionary Dictionary::LoadFile(const std::string& path) {
  YAML::Node node;
  try {
    node = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  std::ostringstream text;
  text << node;
  return LoadString(text.str(), path);
}

bool Dictionary::Has(const std::string& key) const { return bool(impl_->node[key]); }

std::vector<std::string> Dictionary::Keys() const {
  std::vector<std::string> keys;
  for (const auto& kv : impl_->node) keys.push_back(kv.first.as<std::string>());
  return keys;
}

double Dictionary::GetDouble(const std::string& key, Range<double> range) const {
  return impl_->AsDouble(key, impl_->TakeRequired(key), range);
}
int Dictionary::GetInt(const std::string& key, Range<int> range) const {
  return impl_->AsInt(key, impl_->TakeRequired(key), range);
}
bool Dictionary::GetBool(const std::string& key) const {
  return impl_->AsBool(key, impl_->TakeRequired(key));
}
std::string Dictionary::GetString(const std::string& key) const {
  return impl_->AsString(key, impl_->TakeRequired(key));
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
}

Dictionary Dictionary::GetDictionary(const std::string& key) const {
  const YAML::Node v = impl_->TakeRequired(key);
  if (!v.IsMap() && !v.IsNull()) {
    throw impl_->Fail(key, "got " + Describe(v) + ", expected a mapping");
  }
  return Dictionary(impl_->Child(v.IsNull() ? YAML::Node(YAML::NodeType::Map) : v, key));
}

std::optional<Dictionary> Dictionary::GetOptionalDictionary(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return GetDictionary(key);
}

std::vector<Dictionary> Dictionary::GetDictionaryList(const std::string& key) const {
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
}

void Dictionary::MarkAllUsed() const {
  std::vector<std::string> all;
  // Temporarily collect everything below as if unused, then mark it.
  impl_->CollectUnused(impl_->node, impl_->path, all);
  while (!all.empty()) {
    for (const auto& k : all) impl_->used->insert(k);
    all.clear();
    impl_->CollectUnused(impl_->node, impl_->path, all);
  }
}

void Dictionary::CheckAllKeysUsed() const {
  std::vector<std::string> unused;
  impl_->CollectUnused(impl_->node, impl_->path, unused);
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
