// Runs the built xhmap-grid-demo where it cannot start a thread.

#include <string>

#include <gtest/gtest.h>

#include "services/common/testing/run_program.h"

namespace {

using xhmap::testing::kCannotLimit;

TEST(GridDemoMainTest, AnErrorBeforeDdsEndsWithStatus4AndAMessage) {
  std::string error;
  const int status = xhmap::testing::RunWithoutThreads(
      XHMAP_GRID_DEMO_BINARY, "--domain 231 --frames 1 --rate 100", &error);
  if (status == kCannotLimit) GTEST_SKIP() << "the stack limit cannot be raised here";
  if (status == 0) GTEST_SKIP() << "threads start even with a 1 TB stack limit here";
  EXPECT_EQ(status, 4) << error;
  EXPECT_EQ(error.rfind("xhmap-grid-demo: ", 0), 0u) << error;
}

}  // namespace
