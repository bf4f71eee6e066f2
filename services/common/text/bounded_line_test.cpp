#include "services/common/text/bounded_line.h"

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::text {
namespace {

constexpr std::size_t kBound = 4;

// Every read until the end or the first kTooLong, with the line each gave.
std::vector<std::pair<LineRead, std::string>> ReadAll(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::pair<LineRead, std::string>> reads;
  std::string line;
  for (;;) {
    const LineRead read = ReadBoundedLine(in, kBound, &line);
    if (read == LineRead::kEnd) break;
    reads.emplace_back(read, read == LineRead::kLine ? line : "");
    if (read == LineRead::kTooLong) break;
  }
  return reads;
}

using Reads = std::vector<std::pair<LineRead, std::string>>;
constexpr LineRead kLine = LineRead::kLine;
constexpr LineRead kTooLong = LineRead::kTooLong;

TEST(ReadBoundedLineTest, ReadsLinesAsGetlineDoes) {
  EXPECT_EQ(ReadAll(""), Reads{});
  EXPECT_EQ(ReadAll("\n"), (Reads{{kLine, ""}}));
  EXPECT_EQ(ReadAll("a\n\nbc"), (Reads{{kLine, "a"}, {kLine, ""}, {kLine, "bc"}}));
  EXPECT_EQ(ReadAll("a\r\nb\r"), (Reads{{kLine, "a\r"}, {kLine, "b\r"}}));
}

TEST(ReadBoundedLineTest, BoundIsPinnedWithEveryEnding) {
  // Just inside: the bound, then the bound and a '\r'.
  EXPECT_EQ(ReadAll("abcd\nx"), (Reads{{kLine, "abcd"}, {kLine, "x"}}));
  EXPECT_EQ(ReadAll("abcd"), (Reads{{kLine, "abcd"}}));
  EXPECT_EQ(ReadAll("abcd\r\nx"), (Reads{{kLine, "abcd\r"}, {kLine, "x"}}));
  EXPECT_EQ(ReadAll("abcd\r"), (Reads{{kLine, "abcd\r"}}));
  // Just outside.
  EXPECT_EQ(ReadAll("abcde\nx"), (Reads{{kTooLong, ""}}));
  EXPECT_EQ(ReadAll("abcde"), (Reads{{kTooLong, ""}}));
  EXPECT_EQ(ReadAll("abcde\r\n"), (Reads{{kTooLong, ""}}));
  EXPECT_EQ(ReadAll("abcd\rx\n"), (Reads{{kTooLong, ""}}));  // a '\r' inside counts
  EXPECT_EQ(ReadAll("ab\ncdefg\nh"), (Reads{{kLine, "ab"}, {kTooLong, ""}}));
}

TEST(ReadBoundedLineTest, StopsInsideALongLine) {
  std::istringstream in(std::string(1 << 20, 'x') + "\nnext\n");
  std::string line;
  EXPECT_EQ(ReadBoundedLine(in, kBound, &line), LineRead::kTooLong);
  EXPECT_LE(line.size(), kBound + 1);
  EXPECT_EQ(static_cast<std::size_t>(in.tellg()), kBound + 2);
}

TEST(ReadBoundedLineTest, EndSetsEofAndStays) {
  std::istringstream in("a");
  std::string line;
  EXPECT_EQ(ReadBoundedLine(in, kBound, &line), LineRead::kLine);
  EXPECT_TRUE(in.eof());
  EXPECT_FALSE(in.bad());
  EXPECT_EQ(ReadBoundedLine(in, kBound, &line), LineRead::kEnd);
  EXPECT_EQ(line, "");
  EXPECT_EQ(ReadBoundedLine(in, kBound, &line), LineRead::kEnd);
}

TEST(ReadBoundedLineTest, ZeroBoundTakesOnlyEmptyLines) {
  std::istringstream in("\n\r\nx\n");
  std::string line;
  EXPECT_EQ(ReadBoundedLine(in, 0, &line), LineRead::kLine);
  EXPECT_EQ(ReadBoundedLine(in, 0, &line), LineRead::kLine);
  EXPECT_EQ(line, "\r");
  EXPECT_EQ(ReadBoundedLine(in, 0, &line), LineRead::kTooLong);
}

}  // namespace
}  // namespace xhmap::text
