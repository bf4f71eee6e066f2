#include "services/common/config/dictionary.h"

#include <cstdio>
#include <fstream>
#include <initializer_list>

#include <gtest/gtest.h>

#include "services/common/testing/error_of.h"

namespace xhmap::config {
namespace {

constexpr double kPrecision = 1e-12;

using xhmap::testing::ErrorOf;

TEST(DictionaryTest, ReadsTypedValues) {
  const auto d =
      Dictionary::LoadString("a: 1.5\nb: 7\nc: true\nname: left\nlist: [1, 2, 3]\nsub: {x: 2}\n");
  EXPECT_NEAR(d.GetDouble("a"), 1.5, kPrecision);
  EXPECT_EQ(d.GetInt("b", {0, 10}), 7);
  EXPECT_TRUE(d.GetBool("c"));
  EXPECT_EQ(d.GetString("name"), "left");
  EXPECT_EQ(d.GetDoubleList("list", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_NEAR(d.GetDictionary("sub").GetDouble("x"), 2.0, kPrecision);
  EXPECT_NO_THROW(d.CheckAllKeysUsed());
}

TEST(DictionaryTest, FallbacksApplyOnlyToAbsentKeys) {
  const auto d = Dictionary::LoadString("present: 3\n");
  EXPECT_EQ(d.GetInt("absent", 9, {0, 10}), 9);
  EXPECT_EQ(d.GetInt("present", 9, {0, 10}), 3);
  EXPECT_NE(ErrorOf<ConfigError>([&] { d.GetInt("present", 9, {5, 10}); }), "");
}

TEST(DictionaryTest, UnknownKeyIsNamedWithItsPath) {
  const auto d = Dictionary::LoadString("floor:\n  base: 3\n  sprad: 4\n", "obstacle.yaml");
  d.GetDictionary("floor").GetDouble("base");
  EXPECT_EQ(ErrorOf<ConfigError>([&] {
              d.CheckAllKeysUsed();
            }).rfind("obstacle.yaml: floor.sprad: unknown key", 0),
            0u);
}

TEST(DictionaryTest, UnknownKeyInsideListItem) {
  const auto d = Dictionary::LoadString("boxes:\n  - {x: 1}\n  - {x: 2, y: 3}\n");
  for (const auto& b : d.GetDictionaryList("boxes")) b.GetDouble("x");
  EXPECT_NE(ErrorOf<ConfigError>([&] { d.CheckAllKeysUsed(); }).find("boxes[1].y: unknown key"),
            std::string::npos);
}

TEST(DictionaryTest, WrongTypeNamesValueAndExpectation) {
  const auto d = Dictionary::LoadString("rate_hz: fast\n", "camera.yaml");
  EXPECT_EQ(ErrorOf<ConfigError>([&] {
              d.GetDouble("rate_hz", {0.1, 1000});
            }),
            "camera.yaml: rate_hz: got 'fast', expected a finite number in [0.1, 1000]");
}

TEST(DictionaryTest, OutOfRangeNamesValueAndRange) {
  const auto d = Dictionary::LoadString("s:\n  bands: 0\n", "x.yaml");
  EXPECT_EQ(ErrorOf<ConfigError>([&] {
              d.GetDictionary("s").GetInt("bands", {1, 640});
            }),
            "x.yaml: s.bands: got 0, expected an integer in [1, 640]");
}

TEST(DictionaryTest, RejectsNonFiniteNumbers) {
  const auto d = Dictionary::LoadString("a: .nan\nb: .inf\n");
  EXPECT_NE(ErrorOf<ConfigError>([&] { d.GetDouble("a"); }), "");
  EXPECT_NE(ErrorOf<ConfigError>([&] { d.GetDouble("b"); }), "");
}

TEST(DictionaryTest, MissingRequiredKey) {
  const auto d = Dictionary::LoadString("a: 1\n", "f.yaml");
  EXPECT_EQ(ErrorOf<ConfigError>([&] { d.GetDouble("b"); }), "f.yaml: b: missing (required)");
}

TEST(DictionaryTest, ChoiceListsAlternatives) {
  const auto d = Dictionary::LoadString("matcher: census\n", "c.yaml");
  EXPECT_EQ(ErrorOf<ConfigError>([&] {
              d.GetChoice("matcher", {"bm", "sgbm"});
            }),
            "c.yaml: matcher: got 'census', expected one of: bm, sgbm");
}

TEST(DictionaryTest, ListLengthIsChecked) {
  const auto d = Dictionary::LoadString("k: [1, 2]\n");
  EXPECT_NE(
      ErrorOf<ConfigError>([&] { d.GetDoubleList("k", 3); }).find("got 2 numbers, expected 3"),
      std::string::npos);
}

TEST(DictionaryTest, TopLevelMustBeMapping) {
  EXPECT_NE(
      ErrorOf<ConfigError>([] { Dictionary::LoadString("- 1\n- 2\n"); }).find("must be a mapping"),
      std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] { Dictionary::LoadString("a: [1,\n"); }).find("not valid YAML"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] {
              Dictionary::LoadFile("/nonexistent/x.yaml");
            }).find("cannot be read"),
            std::string::npos);
}

TEST(DictionaryTest, MarkAllUsedCoversNestedKeys) {
  const auto d = Dictionary::LoadString("extra:\n  a: {b: 1}\n  c: [ {d: 2} ]\n");
  d.GetDictionary("extra").MarkAllUsed();
  EXPECT_NO_THROW(d.CheckAllKeysUsed());
}

// True when 'text' contains every one of 'parts'; prints what is missing.
::testing::AssertionResult Contains(const std::string& text,
                                    std::initializer_list<const char*> parts) {
  for (const char* part : parts) {
    if (text.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "'" << part << "' not in '" << text << "'";
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(DictionaryTest, NonScalarKeyIsNamedWithItsPathAndPosition) {
  EXPECT_TRUE(
      Contains(ErrorOf<ConfigError>([] { Dictionary::LoadString("? [x, y]\n: 1\n", "c.yaml"); }),
               {"c.yaml:1:", "[x, y]", "expected a string"}));
  EXPECT_TRUE(Contains(
      ErrorOf<ConfigError>([] { Dictionary::LoadString("dds:\n  ? {a: 1}\n  : 2\n", "c.yaml"); }),
      {"c.yaml:2:", "dds", "{a: 1}", "expected a string"}));
  EXPECT_TRUE(Contains(ErrorOf<ConfigError>([] { Dictionary::LoadString("~: 1\n", "c.yaml"); }),
                       {"c.yaml:1:", "key"}));
  EXPECT_TRUE(Contains(ErrorOf<ConfigError>([] { Dictionary::LoadString("'': 1\n", "c.yaml"); }),
                       {"c.yaml:1:", "empty"}));
}

TEST(DictionaryTest, DottedKeyIsRefused) {
  EXPECT_TRUE(Contains(
      ErrorOf<ConfigError>([] { Dictionary::LoadString("\"dds.transport\": udp\n", "c.yaml"); }),
      {"c.yaml:1:", "dds.transport", "'.'", "nested"}));
  EXPECT_TRUE(Contains(
      ErrorOf<ConfigError>([] { Dictionary::LoadString("boxes:\n  'x[0]': 1\n", "c.yaml"); }),
      {"c.yaml:2:", "boxes.x[0]"}));
}

TEST(DictionaryTest, DuplicateKeyIsRefusedAtEveryLevel) {
  EXPECT_EQ(ErrorOf<ConfigError>([] {
              Dictionary::LoadString("dds:\n  transport: udp\ndds:\n  transport: localhost\n",
                                     "c.yaml");
            }),
            "c.yaml:3:1: dds: duplicate key (first given at line 1)");
  EXPECT_EQ(
      ErrorOf<ConfigError>([] { Dictionary::LoadString("a: {b: 1, c: 2, b: 3}\n", "c.yaml"); }),
      "c.yaml:1:17: a.b: duplicate key (first given at line 1)");
  EXPECT_EQ(ErrorOf<ConfigError>(
                [] { Dictionary::LoadString("l:\n  - {x: 1}\n  - {x: 1, x: 2}\n", "c.yaml"); }),
            "c.yaml:3:12: l[1].x: duplicate key (first given at line 3)");
  EXPECT_EQ(ErrorOf<ConfigError>([] { Dictionary::LoadString("a: 1\nb: 2\n"); }), "");
}

TEST(DictionaryTest, ParseErrorsGiveFileAndPosition) {
  EXPECT_EQ(ErrorOf<ConfigError>([] { Dictionary::LoadString("a: 1\nb: [1,\n", "c.yaml"); }),
            "c.yaml:3:1: not valid YAML: end of sequence flow not found");
  const std::string path = ::testing::TempDir() + "/xhmap_dictionary_parse_error.yaml";
  {
    std::ofstream out(path);
    out << "# comment\na: 1\nb: {c: 2\nd: 3\n";
  }
  EXPECT_EQ(ErrorOf<ConfigError>([&] { Dictionary::LoadFile(path); }),
            path + ":4:2: not valid YAML: end of map flow not found");
  std::remove(path.c_str());
}

TEST(DictionaryTest, LoadFileReportsPositionsOfTheFileItself) {
  const std::string path = ::testing::TempDir() + "/xhmap_dictionary_positions.yaml";
  {
    std::ofstream out(path);
    out << "# a comment the loader must not lose\n\na: 1\n\n# more\na: 2\n";
  }
  EXPECT_EQ(ErrorOf<ConfigError>([&] { Dictionary::LoadFile(path); }),
            path + ":6:1: a: duplicate key (first given at line 3)");
  std::remove(path.c_str());
}

TEST(DictionaryTest, DeepNestingIsAnErrorNotACrash) {
  const auto nested = [](int depth) {
    return "a: " + std::string(static_cast<std::size_t>(depth), '[') +
           std::string(static_cast<std::size_t>(depth), ']') + "\n";
  };
  // The top-level mapping is level 0, the value of 'a' level 1, each '[' one more.
  EXPECT_EQ(ErrorOf<ConfigError>([&] { Dictionary::LoadString(nested(Dictionary::kMaxDepth)); }),
            "");
  EXPECT_TRUE(Contains(ErrorOf<ConfigError>([&] {
                         Dictionary::LoadString(nested(Dictionary::kMaxDepth + 1), "c.yaml");
                       }),
                       {"c.yaml:1:", "a", "nested deeper than"}));
  EXPECT_TRUE(
      Contains(ErrorOf<ConfigError>([&] { Dictionary::LoadString(nested(100000), "c.yaml"); }),
               {"c.yaml:"}));
  std::string block;
  for (int i = 0; i < 100000; ++i) block += "- ";
  EXPECT_TRUE(Contains(
      ErrorOf<ConfigError>([&] { Dictionary::LoadString("a:\n  " + block + "x\n", "c.yaml"); }),
      {"c.yaml:"}));
}

TEST(DictionaryTest, SelfReferringAliasIsAnError) {
  EXPECT_TRUE(
      Contains(ErrorOf<ConfigError>([] { Dictionary::LoadString("a: &x [1, *x]\n", "c.yaml"); }),
               {"c.yaml:1:", "a[1]: ", "cycle"}));
  EXPECT_TRUE(
      Contains(ErrorOf<ConfigError>([] { Dictionary::LoadString("a: &x {b: *x}\n", "c.yaml"); }),
               {"c.yaml:1:", "a.b: ", "cycle"}));
  // The same list used twice, side by side, is no cycle.
  EXPECT_EQ(ErrorOf<ConfigError>([] { Dictionary::LoadString("a: &x [1, 2]\nb: [*x, *x]\n"); }),
            "");
}

TEST(DictionaryTest, AliasExpansionIsBounded) {
  // Each level holds ten aliases of the one before: 10^8 values in all.
  std::string yaml = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 8; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    yaml += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) yaml += (j ? ", " : "") + prev;
    yaml += "]\n";
  }
  EXPECT_TRUE(Contains(ErrorOf<ConfigError>([&] { Dictionary::LoadString(yaml, "c.yaml"); }),
                       {"c.yaml:", "more than"}));
  // A few aliases are fine.
  const auto d = Dictionary::LoadString("base: &b {x: 1}\ncopy: *b\n");
  EXPECT_NEAR(d.GetDictionary("copy").GetDouble("x"), 1.0, kPrecision);
}

TEST(DictionaryTest, ValueCountIsPinned) {
  // The list 'a' is one value, its items the others.
  const auto list = [](std::size_t items) {
    std::string yaml = "a: [";
    for (std::size_t i = 0; i < items; ++i) yaml += i ? ",0" : "0";
    return yaml + "]\n";
  };
  EXPECT_EQ(ErrorOf<ConfigError>([&] { Dictionary::LoadString(list(Dictionary::kMaxValues - 1)); }),
            "");
  EXPECT_TRUE(Contains(
      ErrorOf<ConfigError>([&] { Dictionary::LoadString(list(Dictionary::kMaxValues), "c.yaml"); }),
      {"c.yaml:", "more than 100000 values"}));
}

TEST(DictionaryTest, FileSizeIsPinned) {
  const std::string path = ::testing::TempDir() + "/xhmap_dictionary_size.yaml";
  const auto write = [&](std::size_t bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    const std::string head = "a: 1\n#";
    out << head << std::string(bytes - head.size() - 1, 'x') << '\n';
  };
  write(Dictionary::kMaxFileBytes);
  EXPECT_EQ(ErrorOf<ConfigError>([&] { Dictionary::LoadFile(path).GetInt("a"); }), "");
  write(Dictionary::kMaxFileBytes + 1);
  EXPECT_TRUE(Contains(ErrorOf<ConfigError>([&] { Dictionary::LoadFile(path); }),
                       {path.c_str(), "4194305 bytes", "at most 4194304"}));
  std::remove(path.c_str());
}

TEST(DictionaryTest, KeysAndUnusedCheckNeverThrowYamlErrors) {
  const auto d = Dictionary::LoadString("a: 1\n'7': 2\nnull_value:\n");
  EXPECT_EQ(d.Keys(), (std::vector<std::string>{"a", "7", "null_value"}));
  EXPECT_TRUE(Contains(ErrorOf<ConfigError>([&] { d.CheckAllKeysUsed(); }), {"a: unknown key"}));
}

}  // namespace
}  // namespace xhmap::config
