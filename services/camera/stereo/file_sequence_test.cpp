#include "services/camera/stereo/file_sequence.h"

#include <fstream>

#include <gtest/gtest.h>

#include "services/camera/stereo/frame_source.h"
#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::stereo {
namespace {

void Touch(const std::string& path) { std::ofstream(path) << "x"; }

TEST(NumberedPatternTest, FormatsLikePrintf) {
  EXPECT_EQ(NumberedPattern("left_%06d.png").Format(42), "left_000042.png");
  EXPECT_EQ(NumberedPattern("f%d.pgm").Format(7), "f7.pgm");
  EXPECT_EQ(NumberedPattern("f%d.pgm").Format(1234567), "f1234567.pgm");
  EXPECT_EQ(NumberedPattern("%4i").Format(12), "  12");
  EXPECT_EQ(NumberedPattern("100%%_%03u.png").Format(5), "100%_005.png");
  EXPECT_EQ(NumberedPattern("a_%02d").Format(123), "a_123");
}

TEST(NumberedPatternTest, RefusesPatternsWithoutExactlyOneIntegerField) {
  EXPECT_THROW(NumberedPattern("left.png"), std::invalid_argument);
  EXPECT_THROW(NumberedPattern("%d_%d.png"), std::invalid_argument);
  EXPECT_THROW(NumberedPattern("%s.png"), std::invalid_argument);
  EXPECT_THROW(NumberedPattern("left_%"), std::invalid_argument);
  EXPECT_THROW(NumberedPattern("%.3f"), std::invalid_argument);
}

TEST(ExpandGlobTest, SortsMatchesByName) {
  const xhmap::testing::TempDir dir("glob");
  for (const char* name : {"b_2.png", "a_10.png", "a_9.png", "c.txt"}) Touch(dir.File(name));
  const auto files = ExpandGlob(dir.File("*.png"));
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0], dir.File("a_10.png"));
  EXPECT_EQ(files[1], dir.File("a_9.png"));
  EXPECT_EQ(files[2], dir.File("b_2.png"));
  EXPECT_THROW(ExpandGlob(dir.File("*.jpg")), SourceError);
  EXPECT_THROW(ExpandGlob(dir.File("missing_folder/*.png")), SourceError);
}

TEST(FileSequenceTest, PatternEndsAtTheFirstMissingFile) {
  const xhmap::testing::TempDir dir("sequence");
  for (int i = 3; i <= 5; ++i) Touch(dir.File("f_" + std::to_string(i) + ".png"));
  FileSequenceSpec spec;
  spec.pattern = dir.File("f_%d.png");
  spec.start_index = 3;
  const FileSequence seq(spec);
  EXPECT_FALSE(seq.size());
  EXPECT_EQ(seq.Path(0), dir.File("f_3.png"));
  EXPECT_EQ(seq.Path(2), dir.File("f_5.png"));
  EXPECT_FALSE(seq.Path(3));
}

TEST(FileSequenceTest, ListKeepsOrderAndExpandsGlobs) {
  const xhmap::testing::TempDir dir("list");
  for (const char* name : {"x.png", "g2.png", "g1.png"}) Touch(dir.File(name));
  FileSequenceSpec spec;
  spec.files = {dir.File("x.png"), dir.File("g*.png")};
  const FileSequence seq(spec);
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_EQ(seq.Path(0), dir.File("x.png"));
  EXPECT_EQ(seq.Path(1), dir.File("g1.png"));
  EXPECT_EQ(seq.Path(2), dir.File("g2.png"));
  EXPECT_FALSE(seq.Path(3));
}

TEST(FileSequenceTest, NeedsExactlyOneOfPatternAndList) {
  EXPECT_THROW(FileSequence(FileSequenceSpec{}), std::invalid_argument);
  FileSequenceSpec both;
  both.pattern = "a_%d.png";
  both.files = {"a_0.png"};
  EXPECT_THROW(FileSequence{both}, std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::stereo
