#include "services/common/config/dictionary.h"

#include <gtest/gtest.h>

namespace xhmap::config {
namespace {

constexpr double kPrecision = 1e-12;

// Runs 'f' and returns the ConfigError message it threw, or "" if none.
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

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
  EXPECT_NE(ErrorOf([&] { d.GetInt("present", 9, {5, 10}); }), "");
}

TEST(DictionaryTest, UnknownKeyIsNamedWithItsPath) {
  const auto d = Dictionary::LoadString("floor:\n  base: 3\n  sprad: 4\n", "obstacle.yaml");
  d.GetDictionary("floor").GetDouble("base");
  EXPECT_EQ(
      ErrorOf([&] { d.CheckAllKeysUsed(); }).rfind("obstacle.yaml: floor.sprad: unknown key", 0),
      0u);
}

TEST(DictionaryTest, UnknownKeyInsideListItem) {
  const auto d = Dictionary::LoadString("boxes:\n  - {x: 1}\n  - {x: 2, y: 3}\n");
  for (const auto& b : d.GetDictionaryList("boxes")) b.GetDouble("x");
  EXPECT_NE(ErrorOf([&] { d.CheckAllKeysUsed(); }).find("boxes[1].y: unknown key"),
            std::string::npos);
}

TEST(DictionaryTest, WrongTypeNamesValueAndExpectation) {
  const auto d = Dictionary::LoadString("rate_hz: fast\n", "camera.yaml");
  EXPECT_EQ(ErrorOf([&] {
              d.GetDouble("rate_hz", {0.1, 1000});
            }),
            "camera.yaml: rate_hz: got 'fast', expected a finite number in [0.1, 1000]");
}

TEST(DictionaryTest, OutOfRangeNamesValueAndRange) {
  const auto d = Dictionary::LoadString("s:\n  bands: 0\n", "x.yaml");
  EXPECT_EQ(ErrorOf([&] {
              d.GetDictionary("s").GetInt("bands", {1, 640});
            }),
            "x.yaml: s.bands: got 0, expected an integer in [1, 640]");
}

TEST(DictionaryTest, RejectsNonFiniteNumbers) {
  const auto d = Dictionary::LoadString("a: .nan\nb: .inf\n");
  EXPECT_NE(ErrorOf([&] { d.GetDouble("a"); }), "");
  EXPECT_NE(ErrorOf([&] { d.GetDouble("b"); }), "");
}

TEST(DictionaryTest, MissingRequiredKey) {
  const auto d = Dictionary::LoadString("a: 1\n", "f.yaml");
  EXPECT_EQ(ErrorOf([&] { d.GetDouble("b"); }), "f.yaml: b: missing (required)");
}

TEST(DictionaryTest, ChoiceListsAlternatives) {
  const auto d = Dictionary::LoadString("matcher: census\n", "c.yaml");
  EXPECT_EQ(ErrorOf([&] {
              d.GetChoice("matcher", {"bm", "sgbm"});
            }),
            "c.yaml: matcher: got 'census', expected one of: bm, sgbm");
}

TEST(DictionaryTest, ListLengthIsChecked) {
  const auto d = Dictionary::LoadString("k: [1, 2]\n");
  EXPECT_NE(ErrorOf([&] { d.GetDoubleList("k", 3); }).find("got 2 numbers, expected 3"),
            std::string::npos);
}

TEST(DictionaryTest, TopLevelMustBeMapping) {
  EXPECT_NE(ErrorOf([] { Dictionary::LoadString("- 1\n- 2\n"); }).find("must be a mapping"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { Dictionary::LoadString("a: [1,\n"); }).find("not valid YAML"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { Dictionary::LoadFile("/nonexistent/x.yaml"); }).find("cannot be read"),
            std::string::npos);
}

TEST(DictionaryTest, MarkAllUsedCoversNestedKeys) {
  const auto d = Dictionary::LoadString("extra:\n  a: {b: 1}\n  c: [ {d: 2} ]\n");
  d.GetDictionary("extra").MarkAllUsed();
  EXPECT_NO_THROW(d.CheckAllKeysUsed());
}

}  // namespace
}  // namespace xhmap::config
