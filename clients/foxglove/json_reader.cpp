#include "clients/foxglove/json_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

namespace xhmap::foxglove {
namespace {

class Failure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void AppendUtf8(std::uint32_t cp, std::string& out) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The length of the valid UTF-8 sequence at text[at], or 0.
std::size_t Utf8Length(std::string_view text, std::size_t at) {
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char c = b(at);
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1F;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07;
  } else {
    return 0;
  }
  if (at + n > text.size()) return 0;
  for (std::size_t i = 1; i < n; ++i) {
    if ((b(at + i) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(at + i) & 0x3F);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
      (cp >= 0xD800 && cp <= 0xDFFF)) {
    return 0;
  }
  return n;
}

class Parser {
 public:
  Parser(std::string_view text, const JsonLimits& limits) : text_(text), limits_(limits) {}

  JsonValue Document() {
    SkipSpace();
    JsonValue v = Value(0);
    SkipSpace();
    if (at_ != text_.size()) Fail("unexpected text after the value");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw Failure("offset " + std::to_string(at_) + ": " + what);
  }
  bool End() const { return at_ >= text_.size(); }
  char Peek() const { return End() ? '\0' : text_[at_]; }
  void SkipSpace() {
    while (!End() &&
           (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r')) {
      ++at_;
    }
  }
  void Expect(char c) {
    if (Peek() != c || End()) Fail(std::string("expected '") + c + "'");
    ++at_;
  }
  void Literal(std::string_view word) {
    if (text_.substr(at_, word.size()) != word) Fail("unknown literal");
    at_ += word.size();
  }

  JsonValue Value(int depth) {
    if (++values_ > limits_.max_values)
      Fail("more than " + std::to_string(limits_.max_values) + " values");
    JsonValue v;
    switch (Peek()) {
      case '{':
        if (depth >= limits_.max_depth)
          Fail("nested deeper than " + std::to_string(limits_.max_depth));
        Object(v, depth + 1);
        break;
      case '[':
        if (depth >= limits_.max_depth)
          Fail("nested deeper than " + std::to_string(limits_.max_depth));
        Array(v, depth + 1);
        break;
      case '"':
        v.kind = JsonValue::Kind::kString;
        v.string = String();
        break;
      case 't':
        Literal("true");
        v.kind = JsonValue::Kind::kBool;
        v.boolean = true;
        break;
      case 'f':
        Literal("false");
        v.kind = JsonValue::Kind::kBool;
        break;
      case 'n':
        Literal("null");
        break;
      default:
        Number(v);
    }
    return v;
  }

  void Object(JsonValue& v, int depth) {
    v.kind = JsonValue::Kind::kObject;
    Expect('{');
    SkipSpace();
    if (Peek() == '}') {
      ++at_;
      return;
    }
    for (;;) {
      SkipSpace();
      if (Peek() != '"') Fail("expected a string key");
      std::string key = String();
      if (v.Find(key) != nullptr) Fail("duplicate key \"" + key + "\"");
      SkipSpace();
      Expect(':');
      SkipSpace();
      JsonValue member = Value(depth);
      v.members.emplace_back(std::move(key), std::move(member));
      SkipSpace();
      if (Peek() == ',') {
        ++at_;
        continue;
      }
      Expect('}');
      return;
    }
  }

  void Array(JsonValue& v, int depth) {
    v.kind = JsonValue::Kind::kArray;
    Expect('[');
    SkipSpace();
    if (Peek() == ']') {
      ++at_;
      return;
    }
    for (;;) {
      SkipSpace();
      v.items.push_back(Value(depth));
      SkipSpace();
      if (Peek() == ',') {
        ++at_;
        continue;
      }
      Expect(']');
      return;
    }
  }

  unsigned Hex4() {
    if (at_ + 4 > text_.size()) Fail("truncated \\u escape");
    unsigned value = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = text_[at_++];
      value <<= 4;
      if (c >= '0' && c <= '9')
        value |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f')
        value |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        value |= static_cast<unsigned>(c - 'A' + 10);
      else
        Fail("bad \\u escape");
    }
    return value;
  }

  std::string String() {
    Expect('"');
    std::string out;
    for (;;) {
      if (End()) Fail("unterminated string");
      const char c = text_[at_];
      if (c == '"') {
        ++at_;
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) Fail("control character in a string");
      if (c != '\\') {
        const std::size_t n = Utf8Length(text_, at_);
        if (n == 0) Fail("invalid UTF-8 in a string");
        out.append(text_.substr(at_, n));
        at_ += n;
        continue;
      }
      ++at_;
      if (End()) Fail("unterminated escape");
      const char e = text_[at_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = Hex4();
          if (cp >= 0xDC00 && cp <= 0xDFFF) Fail("lone low surrogate");
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (text_.substr(at_, 2) != "\\u") Fail("lone high surrogate");
            at_ += 2;
            const std::uint32_t low = Hex4();
            if (low < 0xDC00 || low > 0xDFFF) Fail("lone high surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          AppendUtf8(cp, out);
          break;
        }
        default:
          Fail("bad escape");
      }
    }
  }

  void Number(JsonValue& v) {
    const std::size_t start = at_;
    const auto digits = [&] {
      const std::size_t from = at_;
      while (!End() && text_[at_] >= '0' && text_[at_] <= '9') ++at_;
      return at_ - from;
    };
    bool integer = true;
    if (Peek() == '-') ++at_;
    if (Peek() == '0') {
      ++at_;
      if (Peek() >= '0' && Peek() <= '9') Fail("leading zero");
    } else if (digits() == 0) {
      Fail("expected a value");
    }
    if (Peek() == '.') {
      ++at_;
      integer = false;
      if (digits() == 0) Fail("expected digits after '.'");
    }
    if (Peek() == 'e' || Peek() == 'E') {
      ++at_;
      integer = false;
      if (Peek() == '+' || Peek() == '-') ++at_;
      if (digits() == 0) Fail("expected exponent digits");
    }
    const std::string literal(text_.substr(start, at_ - start));
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(literal.c_str(), &end);
    if (end != literal.c_str() + literal.size() || !std::isfinite(value)) {
      Fail("number out of range");
    }
    v.kind = JsonValue::Kind::kNumber;
    v.number = value;
    v.integer = integer;
  }

  std::string_view text_;
  const JsonLimits& limits_;
  std::size_t at_ = 0;
  std::size_t values_ = 0;
};

}  // namespace

const JsonValue* JsonValue::Find(std::string_view key) const {
  for (const auto& [name, value] : members) {
    if (name == key) return &value;
  }
  return nullptr;
}

std::optional<JsonValue> ReadJson(std::string_view text, std::string& error,
                                  const JsonLimits& limits) {
  if (text.size() > limits.max_bytes) {
    error = "text of " + std::to_string(text.size()) + " bytes, more than " +
            std::to_string(limits.max_bytes);
    return std::nullopt;
  }
  try {
    return Parser(text, limits).Document();
  } catch (const Failure& e) {
    error = e.what();
    return std::nullopt;
  }
}

std::string JsonQuote(std::string_view text) {
  static const char kHex[] = "0123456789abcdef";
  std::string out = "\"";
  out.reserve(text.size() + 2);
  for (std::size_t at = 0; at < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[at]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c == 0x7F) {
      out += "\\u00";
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
    } else if (c >= 0x80) {
      const std::size_t n = Utf8Length(text, at);
      if (n == 0) {
        out += "\\ufffd";
        ++at;
        continue;
      }
      out.append(text.substr(at, n));
      at += n;
      continue;
    } else {
      out += static_cast<char>(c);
    }
    ++at;
  }
  out += '"';
  return out;
}

}  // namespace xhmap::foxglove
