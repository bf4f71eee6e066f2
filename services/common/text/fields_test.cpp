#include "services/common/text/fields.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::text {
namespace {

TEST(TrimTest, RemovesWhiteSpaceAroundOnly) {
  EXPECT_EQ(Trim(" \t a b \r\n"), "a b");
  EXPECT_EQ(Trim("ab"), "ab");
  EXPECT_EQ(Trim(" \t\r\n"), "");
  EXPECT_EQ(Trim(""), "");
}

TEST(SplitTest, KeepsEmptyFieldsAndSpaces) {
  EXPECT_EQ(Split("a,,b", ','), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(Split("a,", ','), (std::vector<std::string>{"a", ""}));
  EXPECT_EQ(Split(",", ','), (std::vector<std::string>{"", ""}));
  EXPECT_EQ(Split(" a ;b", ';'), (std::vector<std::string>{" a ", "b"}));
  EXPECT_EQ(Split("", ','), std::vector<std::string>{""});
}

TEST(ParseFiniteTest, TakesWholeFiniteNumbers) {
  double v = 0.0;
  EXPECT_TRUE(ParseFinite("1.5", &v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(ParseFinite("+2e3", &v));
  EXPECT_EQ(v, 2000.0);
  EXPECT_TRUE(ParseFinite("-0.25", &v));
  EXPECT_EQ(v, -0.25);
  EXPECT_TRUE(ParseFinite("1.7976931348623157e308", &v));  // the largest double
}

TEST(ParseFiniteTest, RefusesEverythingElseAndKeepsTheValue) {
  double v = 7.0;
  for (const char* bad : {"", "+", "++1", "+-1", " 1", "1 ", "1x", "0x10", "inf", "-inf", "nan",
                          "1e309", "-1e309", "1,5", "."}) {
    EXPECT_FALSE(ParseFinite(bad, &v)) << bad;
    EXPECT_EQ(v, 7.0) << bad;
  }
}

}  // namespace
}  // namespace xhmap::text
