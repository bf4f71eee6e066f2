#ifndef XHMAP_TEXT_BOUNDED_LINE_H_
#define XHMAP_TEXT_BOUNDED_LINE_H_

#include <cstddef>
#include <istream>
#include <streambuf>
#include <string>

namespace xhmap::text {

enum class LineRead {
  kLine,     // 'line' holds the next line, without its "\n"
  kEnd,      // nothing was left to read
  kTooLong,  // the next line is longer than the bound; the rest of it is unread
};

// std::getline with a bound: reads the next line into 'line', without its
// "\n" (a '\r' before it stays, as with std::getline). A line of more than
// 'max_chars' characters, not counting a final '\r', is kTooLong, whether a
// "\n" or the end of the stream ends it; 'line' then holds at most
// max_chars + 1 characters of it and the stream stops inside it, so an
// endless line costs no more than that. Sets eofbit at the end of the stream.
inline LineRead ReadBoundedLine(std::istream& in, std::size_t max_chars, std::string* line) {
  using Traits = std::char_traits<char>;
  line->clear();
  std::streambuf* buffer = in.rdbuf();
  if (buffer == nullptr || !in.good()) return LineRead::kEnd;
  bool newline = false;
  for (;;) {
    const Traits::int_type c = buffer->sbumpc();
    if (Traits::eq_int_type(c, Traits::eof())) {
      in.setstate(std::ios::eofbit);
      break;
    }
    if (Traits::to_char_type(c) == '\n') {
      newline = true;
      break;
    }
    // max_chars + 1 characters may still be a full line and its '\r'; one
    // more is not.
    if (line->size() > max_chars) return LineRead::kTooLong;
    line->push_back(Traits::to_char_type(c));
  }
  if (!newline && line->empty()) return LineRead::kEnd;
  const bool carriage_return = !line->empty() && line->back() == '\r';
  return line->size() - (carriage_return ? 1 : 0) > max_chars ? LineRead::kTooLong
                                                              : LineRead::kLine;
}

}  // namespace xhmap::text

#endif  // XHMAP_TEXT_BOUNDED_LINE_H_
