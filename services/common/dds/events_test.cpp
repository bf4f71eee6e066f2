#include "services/common/dds/events.h"

#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace xhmap::dds {
namespace {

int Lines(const std::string& text) {
  int n = 0;
  for (const char c : text) n += c == '\n';
  return n;
}

TEST(RateLimitedLogTest, PrintsEachKindOncePerInterval) {
  std::ostringstream out;
  RateLimitedLog log(std::chrono::hours(1), &out);
  for (int repeat = 0; repeat < 3; ++repeat) {
    log.Warn("a", "first");
    log.Warn("b", "second");
  }
  EXPECT_EQ(out.str(), "warning: first\nwarning: second\n");
}

TEST(RateLimitedLogTest, CountsWhatItSuppressed) {
  std::ostringstream out;
  RateLimitedLog log(std::chrono::milliseconds(0), &out);
  log.Warn("a", "x");
  log.Warn("a", "x");
  EXPECT_EQ(out.str(), "warning: x\nwarning: x\n");  // interval 0: nothing suppressed

  std::ostringstream out2;
  RateLimitedLog slow(std::chrono::milliseconds(30), &out2);
  slow.Warn("a", "x");
  slow.Warn("a", "x");
  slow.Warn("a", "x");
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  slow.Warn("a", "x");
  EXPECT_EQ(out2.str(), "warning: x\nwarning: x (2 similar suppressed)\n");
}

TEST(RateLimitedLogTest, KindsUpToTheLimitEachGetTheirOwnLimit) {
  std::ostringstream out;
  RateLimitedLog log(std::chrono::hours(1), &out);
  const int kinds = static_cast<int>(RateLimitedLog::kMaxKinds);
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (int k = 0; k < kinds; ++k) log.Warn("kind" + std::to_string(k), "m");
  }
  EXPECT_EQ(Lines(out.str()), kinds);
}

TEST(RateLimitedLogTest, KindsBeyondTheLimitShareOneLimit) {
  // Many more kinds than the log keeps (as a hostile peer could cause):
  // still one line per kept kind, plus one for all the others.
  std::ostringstream out;
  RateLimitedLog log(std::chrono::hours(1), &out);
  const int kinds = static_cast<int>(RateLimitedLog::kMaxKinds) + 1000;
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (int k = 0; k < kinds; ++k) log.Warn("kind" + std::to_string(k), "m");
  }
  EXPECT_EQ(Lines(out.str()), static_cast<int>(RateLimitedLog::kMaxKinds) + 1);
}

}  // namespace
}  // namespace xhmap::dds
