#include "services/common/service/diagnostics.h"

#include <chrono>

#include <gtest/gtest.h>

namespace xhmap::service {
namespace {

using std::chrono::milliseconds;
using Clock = ReportSchedule::Clock;

TEST(ReportScheduleTest, FirstReportIsDueAtOnce) {
  const Clock::time_point t0{};
  const ReportSchedule schedule(std::chrono::seconds(1), t0);
  EXPECT_TRUE(schedule.Due(t0));
}

TEST(ReportScheduleTest, UnchangedStatusWaitsAWholePeriod) {
  const Clock::time_point t0{};
  ReportSchedule schedule(milliseconds(1000), t0);
  schedule.Reported(t0);
  EXPECT_FALSE(schedule.Due(t0 + milliseconds(999)));
  EXPECT_TRUE(schedule.Due(t0 + milliseconds(1000)));
}

TEST(ReportScheduleTest, AChangeIsDueOnceTheMinimumGapHasPassed) {
  const Clock::time_point t0{};
  ReportSchedule schedule(milliseconds(1000), t0, milliseconds(100));
  schedule.Reported(t0);
  EXPECT_FALSE(schedule.Due(t0 + milliseconds(99), true));
  EXPECT_TRUE(schedule.Due(t0 + milliseconds(100), true));
  EXPECT_FALSE(schedule.Due(t0 + milliseconds(100), false));
}

TEST(ReportScheduleTest, AChangeReportStartsANewPeriod) {
  const Clock::time_point t0{};
  ReportSchedule schedule(milliseconds(1000), t0, milliseconds(100));
  schedule.Reported(t0);
  schedule.Reported(t0 + milliseconds(300));  // a change, reported at once
  EXPECT_FALSE(schedule.Due(t0 + milliseconds(1299)));
  EXPECT_TRUE(schedule.Due(t0 + milliseconds(1300)));
  // A flapping input: back again right after the change report waits.
  EXPECT_FALSE(schedule.Due(t0 + milliseconds(399), true));
}

TEST(ReportScheduleTest, AChangeRightAtTheStartIsDue) {
  const Clock::time_point t0{};
  const ReportSchedule schedule(milliseconds(1000), t0, milliseconds(100));
  EXPECT_TRUE(schedule.Due(t0, true));
}

}  // namespace
}  // namespace xhmap::service
