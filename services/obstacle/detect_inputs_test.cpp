#include "services/obstacle/detect_inputs.h"

#include <algorithm>
#include <stdexcept>

#include <gtest/gtest.h>

#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::obstacle {
namespace {

TEST(DetectInputsTest, KindByExtensionInAnyCase) {
  EXPECT_EQ(KindOfInput("a/b.png"), InputKind::kDisparityFile);
  EXPECT_EQ(KindOfInput("b.PGM"), InputKind::kDisparityFile);
  EXPECT_EQ(KindOfInput("b.pfm"), InputKind::kDisparityFile);
  EXPECT_EQ(KindOfInput("run.MCAP"), InputKind::kMcap);
  EXPECT_THROW(KindOfInput("frame.jpg"), std::invalid_argument);
  EXPECT_THROW(KindOfInput("frame"), std::invalid_argument);
}

TEST(DetectInputsTest, NaturalOrderComparesDigitRunsAsNumbers) {
  std::vector<std::string> names = {"f10.png", "f9.png", "f100.png", "f09.png", "g1.png", "f1.png"};
  std::sort(names.begin(), names.end(), NaturalLess);
  EXPECT_EQ(names, (std::vector<std::string>{"f1.png", "f9.png", "f09.png", "f10.png", "f100.png",
                                             "g1.png"}));
  EXPECT_FALSE(NaturalLess("a2", "a2"));
  EXPECT_TRUE(NaturalLess("a", "a0"));
  EXPECT_TRUE(NaturalLess("left_000099", "left_000100"));
  // Runs longer than any integer type.
  EXPECT_TRUE(NaturalLess("x99999999999999999999999", "x100000000000000000000000"));
}

TEST(DetectInputsTest, FoldersExpandToTheirDisparityFilesInNaturalOrder) {
  const testing::TempDir dir("detect_inputs");
  for (const char* name : {"d10.pfm", "d2.png", "d1.pgm", "notes.txt", "left.jpg"}) {
    dir.Write(std::string("frames/") + name, "x");
  }
  const std::string single = dir.Write("single.pfm", "x");
  const std::vector<std::string> out = ExpandInputs({single, dir.File("frames")});
  EXPECT_EQ(out, (std::vector<std::string>{single, dir.File("frames/d1.pgm"),
                                           dir.File("frames/d2.png"), dir.File("frames/d10.pfm")}));
}

TEST(DetectInputsTest, RefusesWhatCannotBeAnInputNamingIt) {
  const testing::TempDir dir("detect_inputs_bad");
  const std::string missing = dir.File("missing.pfm");
  EXPECT_NE(testing::ErrorOf<std::invalid_argument>([&] { ExpandInputs({missing}); }).find(missing),
            std::string::npos);
  const std::string text = dir.Write("frame.txt", "x");
  EXPECT_NE(testing::ErrorOf<std::invalid_argument>([&] { ExpandInputs({text}); }).find(text),
            std::string::npos);
  dir.Write("empty/readme.txt", "x");
  EXPECT_NE(testing::ErrorOf<std::invalid_argument>([&] {
              ExpandInputs({dir.File("empty")});
            }).find("no disparity files"),
            std::string::npos);
  // One recording alone is an input; with anything else it is not.
  const std::string mcap = dir.Write("run.mcap", "x");
  EXPECT_EQ(ExpandInputs({mcap}), std::vector<std::string>{mcap});
  const std::string frame = dir.Write("f.pfm", "x");
  EXPECT_NE(testing::ErrorOf<std::invalid_argument>([&] {
              ExpandInputs({frame, mcap});
            }).find(mcap),
            std::string::npos);
}

}  // namespace
}  // namespace xhmap::obstacle
