#include "clients/record/message_definition.h"

#include <sstream>

#include "clients/record/message_texts.h"

namespace xhmap::record {
namespace {

// Deeper nesting than any real message has: a cycle in the definitions.
constexpr int kMaxDepth = 50;

const std::set<std::string>& Primitives() {
  static const std::set<std::string> primitives = {
      "bool",   "byte",  "char",   "float32", "float64", "int8",   "uint8",  "int16",
      "uint16", "int32", "uint32", "int64",   "uint64",  "string", "wstring"};
  return primitives;
}

bool TypeChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '/';
}

// "pkg/msg/Type" -> "pkg/Type"; other forms are returned as they are.
std::string ShortName(const std::string& type) {
  const auto first = type.find('/');
  const auto last = type.rfind('/');
  if (first == std::string::npos || first == last) return type;
  return type.substr(0, first) + type.substr(last);
}

std::string PackageOf(const std::string& type) { return type.substr(0, type.find('/')); }

}  // namespace

std::set<std::string> MessageDependencies(const std::string& text, const std::string& package) {
  std::set<std::string> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos) continue;
    const std::size_t start = i;
    while (i < line.size() && TypeChar(line[i])) ++i;
    if (i == start) continue;  // a comment, or not a field
    std::string type = line.substr(start, i - start);
    if (i < line.size() && line[i] == '[') {
      i = line.find(']', i);
      if (i == std::string::npos) continue;
      ++i;
    }
    // A field's type is followed by white space and its name.
    if (i >= line.size() || (line[i] != ' ' && line[i] != '\t')) continue;
    if (Primitives().count(type) != 0 || type.rfind("string<=", 0) == 0) continue;
    out.insert(type.find('/') == std::string::npos ? package + "/" + type : type);
  }
  return out;
}

std::string FullMessageDefinition(const std::string& root_type, const MessageTextLookup& lookup) {
  const std::string root = ShortName(root_type);
  std::set<std::string> seen;
  std::function<std::string(const std::string&, int)> append = [&](const std::string& type,
                                                                   int depth) {
    if (depth > kMaxDepth) throw UnknownMessageType("definition of " + root + " nests too deep");
    const std::string* text = lookup(type);
    if (text == nullptr) {
      throw UnknownMessageType("no message definition for " + type +
                               (type == root ? "" : " (used by " + root + ")"));
    }
    std::string out = *text;
    for (const std::string& dependency : MessageDependencies(*text, PackageOf(type))) {
      if (!seen.insert(dependency).second) continue;
      out += "\n" + std::string(80, '=') + "\nMSG: " + dependency + "\n";
      out += append(dependency, depth + 1);
    }
    return out;
  };
  return append(root, 0);
}

std::string FullMessageDefinition(const std::string& root_type) {
  return FullMessageDefinition(root_type, [](const std::string& type) -> const std::string* {
    const auto& texts = BuiltInMessageTexts();
    const auto it = texts.find(type);
    return it == texts.end() ? nullptr : &it->second;
  });
}

}  // namespace xhmap::record
