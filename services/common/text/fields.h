#ifndef XHMAP_TEXT_FIELDS_H_
#define XHMAP_TEXT_FIELDS_H_

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace xhmap::text {

// 'text' without the spaces, tabs, carriage returns and newlines around it.
inline std::string Trim(std::string_view text) {
  constexpr std::string_view kSpace = " \t\r\n";
  const auto first = text.find_first_not_of(kSpace);
  if (first == std::string_view::npos) return "";
  const auto last = text.find_last_not_of(kSpace);
  return std::string(text.substr(first, last - first + 1));
}

// The fields of 'text' between 'separator's, as written (not trimmed), so
// always one more than the separators: "a,,b" is {"a", "", "b"}, "a," is
// {"a", ""} and "" is {""}.
inline std::vector<std::string> Split(std::string_view text, char separator) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  for (;;) {
    const auto end = text.find(separator, begin);
    fields.emplace_back(text.substr(begin, end == std::string_view::npos ? end : end - begin));
    if (end == std::string_view::npos) return fields;
    begin = end + 1;
  }
}

// True when the whole of 'text' is one finite number in decimal or
// exponent notation (a leading '+' allowed, no spaces, no "inf" or "nan"),
// then in 'value'; the same in every locale.
inline bool ParseFinite(std::string_view text, double* value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  // std::from_chars takes a '-' but no '+'; one '+' before a digit is
  // allowed here ("+-1" is not).
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && *begin == '-') return false;
  }
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

}  // namespace xhmap::text

#endif  // XHMAP_TEXT_FIELDS_H_
