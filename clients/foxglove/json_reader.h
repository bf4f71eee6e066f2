#ifndef XHMAP_FOXGLOVE_JSON_READER_H_
#define XHMAP_FOXGLOVE_JSON_READER_H_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace xhmap::foxglove {

// A JSON value as ReadJson reads it (RFC 8259).
struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  bool integer = false;  // the number was written without fraction or exponent
  std::string string;
  std::vector<JsonValue> items;                            // kArray
  std::vector<std::pair<std::string, JsonValue>> members;  // kObject, in order

  // The member 'key' of an object, or null.
  const JsonValue* Find(std::string_view key) const;
};

// What ReadJson accepts at most.
struct JsonLimits {
  std::size_t max_bytes = 64 * 1024;
  int max_depth = 8;              // nested arrays and objects
  std::size_t max_values = 4096;  // values of every kind in the whole text
};

// Reads one JSON text, strictly: exactly one value with only whitespace
// around it, no comments, no trailing commas, no duplicate object keys, no
// control characters or lone surrogates in strings, no leading zeros, NaN or
// Infinity; within 'limits'. On failure returns nothing and sets 'error' to
// what and where ("offset 12: expected ':'").
std::optional<JsonValue> ReadJson(std::string_view text, std::string& error,
                                  const JsonLimits& limits = {});

// 'text' as a JSON string literal, quotes included; bytes that are not
// valid UTF-8 become U+FFFD.
std::string JsonQuote(std::string_view text);

}  // namespace xhmap::foxglove

#endif  // XHMAP_FOXGLOVE_JSON_READER_H_
