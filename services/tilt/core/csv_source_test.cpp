#include "services/tilt/core/csv_source.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <streambuf>
#include <string>

#include <gtest/gtest.h>

#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;

TiltLog Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseTiltCsv(in, "log.csv");
}

// The TiltSourceError message parsing 'text' gives, or "" if none.
std::string ParseError(const std::string& text) {
  return xhmap::testing::ErrorOf<TiltSourceError>([&] { Parse(text); });
}

TEST(ParseTiltCsvTest, AngleLog) {
  const TiltLog log =
      Parse("# recorded on the bench\nt,roll,pitch\n0.0,0.1,-0.2\n\n0.5, 0.15 ,+0.05\r\n");
  EXPECT_EQ(log.format, CsvFormat::kAngles);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_NEAR(log.samples[1].stamp_s, 0.5, kPrecision);
  EXPECT_NEAR(log.samples[1].roll_rad, 0.15, kPrecision);
  EXPECT_NEAR(log.samples[1].pitch_rad, 0.05, kPrecision);
  EXPECT_FALSE(log.samples[0].has_accel);
}

TEST(ParseTiltCsvTest, AccelLogGivesAngles) {
  const TiltLog log = Parse("t, ax, ay, az\n1.0,0,0,9.81\n1.02,-1.7,0,9.66\n");
  EXPECT_EQ(log.format, CsvFormat::kAccel);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_TRUE(log.samples[1].has_accel);
  EXPECT_NEAR(log.samples[1].accel_mps2.x(), -1.7, kPrecision);
  EXPECT_NEAR(log.samples[1].pitch_rad, std::atan2(1.7, 9.66), kPrecision);  // nose down
  EXPECT_NEAR(log.samples[1].roll_rad, 0.0, kPrecision);
}

TEST(ParseTiltCsvTest, BadLinesNameTheirLineNumber) {
  const struct {
    const char* text;
    const char* error;
  } kCases[] = {
      {"", "log.csv: empty (no header line)"},
      {"# only a comment\n", "log.csv: empty (no header line)"},
      {"t,roll\n0,0\n", "log.csv:1: the header must be"},
      {"time,roll,pitch\n", "log.csv:1: the header must be"},
      {"t,roll,pitch\n", "log.csv: no data rows after the header"},
      {"t,roll,pitch\n0,0\n", "log.csv:2: expected 3 fields (t,roll,pitch), got 2"},
      {"t,roll,pitch\n0,0,0,0\n", "log.csv:2: expected 3 fields (t,roll,pitch), got 4"},
      {"t,roll,pitch\n0,0,0,\n", "log.csv:2: expected 3 fields (t,roll,pitch), got 4"},
      {"t,roll,pitch\n0,0,0\n\n# c\n1,abc,0\n",
       "log.csv:5: roll: expected a finite number, got 'abc'"},
      {"t,roll,pitch\n0,0,1.2.3\n", "log.csv:2: pitch: expected a finite number, got '1.2.3'"},
      {"t,roll,pitch\n0,,0\n", "log.csv:2: roll: expected a finite number, got ''"},
      {"t,roll,pitch\nnan,0,0\n", "log.csv:2: t: expected a finite number, got 'nan'"},
      {"t,roll,pitch\n0,inf,0\n", "log.csv:2: roll: expected a finite number, got 'inf'"},
      {"t,roll,pitch\n0,5,0\n", "log.csv:2: roll: 5 is outside [-pi, pi] (radians expected)"},
      {"t,roll,pitch\n0,0,-2\n", "log.csv:2: pitch: -2 is outside [-pi/2, pi/2]"},
      {"t,roll,pitch\n0,0,0\n0.1,0,0\n0.1,0,0\n", "log.csv:4: t: 0.1 s is not after"},
      {"t,roll,pitch\n1,0,0\n0.5,0,0\n", "log.csv:3: t: 0.5 s is not after the previous row's 1 s"},
      {"t,ax,ay,az\n0,0,0,9.8\n1,0,9.8\n", "log.csv:3: expected 4 fields (t,ax,ay,az), got 3"},
      {"t,ax,ay,az\n0,0,0,0\n", "log.csv:2: ax, ay, az: the acceleration is too small"},
  };
  for (const auto& c : kCases) {
    const std::string error = ParseError(c.text);
    EXPECT_EQ(error.rfind(c.error, 0), 0u) << "input: '" << c.text << "'\nerror: " << error;
  }
}

TEST(LoadTiltCsvTest, MissingFileIsNamed) {
  try {
    LoadTiltCsv("/nonexistent/tilt.csv");
    FAIL() << "no error";
  } catch (const TiltSourceError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/tilt.csv: cannot be opened for reading");
  }
}

TEST(LoadTiltCsvTest, ReadsFileAndNamesItInErrors) {
  const xhmap::testing::TempDir dir("tilt_csv");
  const std::string good = dir.Write("good.csv", "t,roll,pitch\n0,0.1,0.2\n");
  const std::string bad = dir.Write("bad.csv", "t,roll,pitch\n0,0.1,0.2\n0.1,x,0\n");
  EXPECT_EQ(LoadTiltCsv(good).samples.size(), 1u);
  try {
    LoadTiltCsv(bad);
    FAIL() << "no error";
  } catch (const TiltSourceError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":3: roll:", 0), 0u) << e.what();
  }
  CsvSourceOptions o;
  o.path = good;
  CsvTiltSource source(o);
  EXPECT_EQ(source.log().samples.size(), 1u);
}

TiltLog ThreeRows() { return Parse("t,roll,pitch\n10.0,0.1,0\n10.1,0.2,0\n10.3,0.3,0\n"); }

TEST(CsvTiltSourceTest, ReplaysInRealTime) {
  CsvTiltSource source(ThreeRows(), false);
  auto s = source.Next(100.0);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->roll_rad, 0.1, kPrecision);
  EXPECT_NEAR(s->stamp_s, 100.0, kPrecision);
  EXPECT_FALSE(source.Next(100.05).has_value());  // row 2 due at 100.1
  s = source.Next(100.12);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->roll_rad, 0.2, kPrecision);
  EXPECT_NEAR(s->stamp_s, 100.1, kPrecision);  // the row's time, not the call's
  EXPECT_FALSE(source.Finished());
  EXPECT_FALSE(source.Next(100.2).has_value());
  s = source.Next(100.3);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->roll_rad, 0.3, kPrecision);
  EXPECT_TRUE(source.Finished());
  EXPECT_FALSE(source.Next(200.0).has_value());
  EXPECT_EQ(source.skipped_rows(), 0u);
}

TEST(CsvTiltSourceTest, SlowCallerSkipsRows) {
  CsvTiltSource source(ThreeRows(), false);
  source.Next(0.0);
  const auto s = source.Next(0.5);  // rows 2 and 3 are both due
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->roll_rad, 0.3, kPrecision);
  EXPECT_EQ(source.skipped_rows(), 1u);
  EXPECT_TRUE(source.Finished());
}

TEST(CsvTiltSourceTest, LoopsWithMeanSpacing) {
  // Span 0.3 s over 2 gaps: the log restarts 0.15 s after its last row, so
  // one pass lasts 0.45 s.
  CsvTiltSource source(ThreeRows(), true);
  source.Next(0.0);
  source.Next(0.1);
  source.Next(0.3);
  EXPECT_FALSE(source.Next(0.44).has_value());
  auto s = source.Next(0.46);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->roll_rad, 0.1, kPrecision);
  EXPECT_NEAR(s->stamp_s, 0.45, kPrecision);
  s = source.Next(0.45 * 3 + 0.31);  // third pass, third row
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->roll_rad, 0.3, kPrecision);
  EXPECT_NEAR(s->stamp_s, 0.45 * 3 + 0.3, 1e-9);
  EXPECT_FALSE(source.Finished());
  EXPECT_EQ(source.skipped_rows(), 2u + 3u + 2u);
}

TEST(CsvTiltSourceTest, RefusesLogsItCannotReplay) {
  EXPECT_THROW(CsvTiltSource(TiltLog{}, false), TiltSourceError);
  EXPECT_THROW(CsvTiltSource(Parse("t,roll,pitch\n0,0,0\n"), true), TiltSourceError);
  EXPECT_NO_THROW(CsvTiltSource(Parse("t,roll,pitch\n0,0,0\n"), false));
}

TEST(ParseTiltCsvTest, RefusesAbsurdStampsAndSteps) {
  const struct {
    const char* text;
    const char* error;
  } kCases[] = {
      {"t,roll,pitch\n0,0,0\n1e-300,0,0\n",
       "log.csv:3: t: 1e-300 s is only 1e-300 s after the previous row's 0 s (rows must be at "
       "least 1e-06 s apart)"},
      {"t,roll,pitch\n0,0,0\n0.00000099,0,0\n", "log.csv:3: t: 0.00000099 s is only 9.9e-07 s"},
      {"t,roll,pitch\n-1e308,0,0\n1e308,0,0\n",
       "log.csv:2: t: -1e308 s is outside [-1e+10, 1e+10] s"},
      {"t,roll,pitch\n0,0,0\n1e308,0,0\n", "log.csv:3: t: 1e308 s is outside [-1e+10, 1e+10] s"},
      {"t,roll,pitch\n10000000000.001,0,0\n", "log.csv:2: t: 10000000000.001 s is outside"},
      {"t,ax,ay,az\n-10000000000.001,0,0,9.8\n", "log.csv:2: t: -10000000000.001 s is outside"},
  };
  for (const auto& c : kCases) {
    const std::string error = ParseError(c.text);
    EXPECT_EQ(error.rfind(c.error, 0), 0u) << "input: '" << c.text << "'\nerror: " << error;
  }
  // Just inside both bounds.
  EXPECT_EQ(ParseError("t,roll,pitch\n-1e10,0,0\n0,0,0\n0.000001,0,0\n1e10,0,0\n"), "");
}

// Serves 'count' copies of one character, one 4096-byte chunk at a time,
// and counts what it served.
class RepeatedCharBuffer : public std::streambuf {
 public:
  RepeatedCharBuffer(char c, std::size_t count) : chunk_(4096, c), left_(count) {}
  std::size_t served() const { return served_; }

 protected:
  int_type underflow() override {
    if (left_ == 0) return traits_type::eof();
    const std::size_t n = std::min(left_, chunk_.size());
    left_ -= n;
    served_ += n;
    setg(chunk_.data(), chunk_.data(), chunk_.data() + n);
    return traits_type::to_int_type(chunk_[0]);
  }

 private:
  std::string chunk_;
  std::size_t left_;
  std::size_t served_ = 0;
};

TEST(ParseTiltCsvTest, LineLengthIsBounded) {
  ASSERT_EQ(kMaxTiltCsvLineChars, 4096u);
  const std::string header = "t,roll,pitch\n";
  const std::string row = "0,0.1,0.2";
  // Padded with blanks, which the parser trims, to exactly the bound.
  const std::string longest = std::string(kMaxTiltCsvLineChars - row.size(), ' ') + row;
  EXPECT_EQ(ParseError(header + longest + "\n"), "");
  EXPECT_EQ(ParseError(header + longest + "\r\n"), "");  // the '\r' of "\r\n" is not counted
  EXPECT_EQ(ParseError(header + longest), "");           // no newline at the end
  const std::string too_long = "log.csv:2: longer than 4096 characters";
  EXPECT_EQ(ParseError(header + " " + longest + "\n").rfind(too_long, 0), 0u);
  EXPECT_EQ(ParseError(header + " " + longest).rfind(too_long, 0), 0u);
  EXPECT_EQ(ParseError(header + " " + longest + "\r\n").rfind(too_long, 0), 0u);
  // A comment line is bounded too.
  EXPECT_EQ(ParseError("#" + std::string(kMaxTiltCsvLineChars, 'x') + "\n" + header + row)
                .rfind("log.csv:1: longer than 4096 characters", 0),
            0u);
}

TEST(ParseTiltCsvTest, EndlessLineIsNotReadIntoMemory) {
  RepeatedCharBuffer buffer('1', std::size_t{16} << 20);  // 16 MiB, no newline
  std::istream in(&buffer);
  try {
    ParseTiltCsv(in, "endless.csv");
    FAIL() << "no error";
  } catch (const TiltSourceError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("endless.csv:1: longer than 4096 characters", 0), 0u)
        << std::string(e.what()).substr(0, 200);
  }
  EXPECT_LE(buffer.served(), 2u * 4096u);
}

TEST(LoadTiltCsvTest, LongLineErrorNamesTheFile) {
  const xhmap::testing::TempDir dir("tilt_csv_long");
  const std::string path =
      dir.Write("long.csv", "t,roll,pitch\n0,0,0\n" + std::string(5000, '1') + "\n");
  try {
    LoadTiltCsv(path);
    FAIL() << "no error";
  } catch (const TiltSourceError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":3: longer than 4096 characters", 0), 0u)
        << std::string(e.what()).substr(0, 200);
  }
}

TiltLog HandBuilt(std::initializer_list<double> stamps) {
  TiltLog log;
  for (double t : stamps) {
    TiltSample s;
    s.stamp_s = t;
    log.samples.push_back(s);
  }
  return log;
}

TEST(CsvTiltSourceTest, RefusesHandBuiltLogsWithBadStamps) {
  const double nan = std::nan("");
  for (bool loop : {false, true}) {
    EXPECT_THROW(CsvTiltSource(HandBuilt({0.0, 1e-300}), loop), TiltSourceError);
    EXPECT_THROW(CsvTiltSource(HandBuilt({-1e308, 1e308}), loop), TiltSourceError);
    EXPECT_THROW(CsvTiltSource(HandBuilt({0.0, nan}), loop), TiltSourceError);
    EXPECT_THROW(CsvTiltSource(HandBuilt({1.0, 0.5}), loop), TiltSourceError);
    EXPECT_NO_THROW(CsvTiltSource(HandBuilt({0.0, kMinTiltLogStep_s}), loop));
  }
  EXPECT_THROW(CsvTiltSource(HandBuilt({nan}), false), TiltSourceError);
  try {
    CsvTiltSource(HandBuilt({0.0, 1.0, 1.0 + 1e-300}), true);
    FAIL() << "no error";
  } catch (const TiltSourceError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("tilt log: row 3:", 0), 0u) << e.what();
  }
}

TEST(CsvTiltSourceTest, LoopSurvivesAnyClock) {
  // The shortest period a log can have: two rows kMinTiltLogStep_s apart.
  CsvTiltSource source(Parse("t,roll,pitch\n0,0.1,0\n0.000001,0.2,0\n"), true);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(source.Next(std::nan("")).has_value());
  EXPECT_FALSE(source.Next(inf).has_value());
  ASSERT_TRUE(source.Next(0.0).has_value());
  double last_stamp_s = 0.0;
  // 1e6 s is 5e11 passes of 2 us; 4e12 s about 2^60.8 passes, still counted.
  for (double now_s : {1.0, 1e6, 4e12}) {
    const auto s = source.Next(now_s);
    ASSERT_TRUE(s.has_value()) << now_s;
    EXPECT_TRUE(std::isfinite(s->stamp_s));
    EXPECT_GT(s->stamp_s, last_stamp_s);
    EXPECT_LE(s->stamp_s, now_s + 1e-3);
    last_stamp_s = s->stamp_s;
  }
  // Past 2^62 rows the counters would overflow: no more rows, no garbage.
  for (double now_s : {5e12, 1e300, 1.7e308, -1e300, -inf, inf}) {
    EXPECT_FALSE(source.Next(now_s).has_value()) << now_s;
  }
  EXPECT_FALSE(source.Finished());
}

TEST(CsvTiltSourceTest, PlainReplaySurvivesAnyClock) {
  CsvTiltSource source(Parse("t,roll,pitch\n-1e10,0.1,0\n1e10,0.2,0\n"), false);
  ASSERT_TRUE(source.Next(-1e300).has_value());
  EXPECT_FALSE(source.Next(std::nan("")).has_value());
  const auto s = source.Next(1e300);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->stamp_s, -1e300 + 2e10, 1e290);
  EXPECT_TRUE(source.Finished());
}

}  // namespace
}  // namespace xhmap::tilt
