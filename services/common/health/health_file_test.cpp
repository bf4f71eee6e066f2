#include "services/common/health/health_file.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "services/common/testing/temp_dir.h"

namespace xhmap::health {
namespace {

constexpr double kT0 = 1000.0;
constexpr double kMaxAge = 5.0;

Record At(double time_s, int level = 0, std::string message = "ok") {
  return {level, time_s, std::move(message)};
}

std::string ParseError(const std::string& text) {
  std::string error;
  EXPECT_FALSE(ParseRecord(text, &error).has_value()) << text;
  return error;
}

TEST(HealthFileTest, ARecordReadsBackAsWritten) {
  std::string error;
  const auto back = ParseRecord(FormatRecord(At(1766000000.25, 1, "tilt stale")), &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->level, 1);
  EXPECT_DOUBLE_EQ(back->time_s, 1766000000.25);
  EXPECT_EQ(back->message, "tilt stale");
}

TEST(HealthFileTest, AMessageStaysOneLine) {
  EXPECT_EQ(FormatRecord(At(2.0, 0, "a\nb\rc")), "level 0\ntime 2.000\nmessage a b c\n");
  std::string error;
  const auto back = ParseRecord(FormatRecord(At(2.0, 0, "")), &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->message, "");
}

TEST(HealthFileTest, AgeJustInsideIsHealthyJustOutsideIsNot) {
  EXPECT_TRUE(Judge(At(kT0), kT0 + kMaxAge, kMaxAge).healthy);
  const Verdict old = Judge(At(kT0), kT0 + kMaxAge + 0.001, kMaxAge);
  EXPECT_FALSE(old.healthy);
  EXPECT_NE(old.reason.find("stale"), std::string::npos) << old.reason;
}

TEST(HealthFileTest, ATimeAheadOfTheClockHasTheSameBound) {
  EXPECT_TRUE(Judge(At(kT0 + kMaxAge), kT0, kMaxAge).healthy);
  const Verdict ahead = Judge(At(kT0 + kMaxAge + 0.001), kT0, kMaxAge);
  EXPECT_FALSE(ahead.healthy);
  EXPECT_NE(ahead.reason.find("ahead of the clock"), std::string::npos) << ahead.reason;
}

TEST(HealthFileTest, WarnIsHealthyErrorAndStaleAreNot) {
  EXPECT_TRUE(Judge(At(kT0, 0), kT0, kMaxAge).healthy);
  EXPECT_TRUE(Judge(At(kT0, 1), kT0, kMaxAge).healthy);
  const Verdict error = Judge(At(kT0, kErrorLevel, "no disparity"), kT0, kMaxAge);
  EXPECT_FALSE(error.healthy);
  EXPECT_NE(error.reason.find("level ERROR 'no disparity'"), std::string::npos) << error.reason;
  EXPECT_FALSE(Judge(At(kT0, kMaxLevel), kT0, kMaxAge).healthy);
}

TEST(HealthFileTest, LevelsOutsideTheDiagnosticLevelsAreRefused) {
  std::string error;
  EXPECT_TRUE(ParseRecord("level 3\ntime 1\nmessage x\n", &error).has_value()) << error;
  EXPECT_NE(ParseError("level 4\ntime 1\nmessage x\n").find("level N"), std::string::npos);
  ParseError("level -1\ntime 1\nmessage x\n");
  ParseError("level 1.5\ntime 1\nmessage x\n");
  ParseError("level \ntime 1\nmessage x\n");
}

TEST(HealthFileTest, GarbledTextIsRefusedWithTheLine) {
  EXPECT_NE(ParseError("level 0\ntime nan\nmessage x\n").find("'time nan'"), std::string::npos);
  ParseError("level 0\ntime 1e999\nmessage x\n");
  ParseError("level 0\ntimes 1\nmessage x\n");
  EXPECT_NE(ParseError("level 0\ntime 1\n").find("found 2"), std::string::npos);
  ParseError("level 0\ntime 1\nmessage x\nextra\n");
  ParseError("time 1\nlevel 0\nmessage x\n");
  ParseError("");
}

TEST(HealthFileTest, AWrittenFileJudgesLikeItsRecord) {
  const testing::TempDir dir("health");
  const std::string path = dir.File("status");
  std::string error;
  ASSERT_TRUE(WriteRecord(path, At(kT0, 1, "first"), &error)) << error;
  ASSERT_TRUE(WriteRecord(path, At(kT0, kErrorLevel, "second"), &error)) << error;
  const Verdict v = JudgeFile(path, kT0 + 1.0, kMaxAge);
  EXPECT_FALSE(v.healthy);
  EXPECT_NE(v.reason.find("'second'"), std::string::npos) << v.reason;
  // The rename leaves nothing beside the file.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

TEST(HealthFileTest, AFileThatCannotBeWrittenSaysWhy) {
  const testing::TempDir dir("health");
  const std::string path = dir.File("missing/status");
  std::string error;
  EXPECT_FALSE(WriteRecord(path, At(kT0), &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

TEST(HealthFileTest, AMissingOrGarbledFileIsUnhealthy) {
  const testing::TempDir dir("health");
  const Verdict missing = JudgeFile(dir.File("none"), kT0, kMaxAge);
  EXPECT_FALSE(missing.healthy);
  EXPECT_NE(missing.reason.find("no status file"), std::string::npos) << missing.reason;
  const Verdict garbled = JudgeFile(dir.Write("bad", "level 0\n"), kT0, kMaxAge);
  EXPECT_FALSE(garbled.healthy);
  EXPECT_NE(garbled.reason.find("garbled"), std::string::npos) << garbled.reason;
}

TEST(HealthFileTest, FileSizeJustInsideAndOutsideTheBound) {
  const testing::TempDir dir("health");
  const std::string head = FormatRecord(At(kT0, 0, ""));
  // A message that makes the file exactly kMaxFileBytes long, then one more.
  const std::string fits(kMaxFileBytes - head.size(), 'x');
  const std::string path = dir.File("status");
  std::string error;
  ASSERT_TRUE(WriteRecord(path, At(kT0, 0, fits), &error)) << error;
  ASSERT_EQ(std::filesystem::file_size(path), kMaxFileBytes);
  EXPECT_TRUE(JudgeFile(path, kT0, kMaxAge).healthy);
  ASSERT_TRUE(WriteRecord(path, At(kT0, 0, fits + "x"), &error)) << error;
  const Verdict big = JudgeFile(path, kT0, kMaxAge);
  EXPECT_FALSE(big.healthy);
  EXPECT_NE(big.reason.find("over 4096 bytes"), std::string::npos) << big.reason;
}

}  // namespace
}  // namespace xhmap::health
