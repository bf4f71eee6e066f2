// Runs the built xhmap-grid-viewer where it cannot start a thread.

#include <string>

#include <gtest/gtest.h>

#include "services/common/testing/run_program.h"

namespace {

using xhmap::testing::kCannotLimit;

TEST(GridViewerMainTest, AnErrorBeforeDdsEndsWithStatus4AndAMessage) {
  std::string error;
  const int status = xhmap::testing::RunWithoutThreads(
      XHMAP_GRID_VIEWER_BINARY, "--domain 231 --frames 1 --timeout 1 --plain", &error);
  if (status == kCannotLimit) GTEST_SKIP() << "the stack limit cannot be raised here";
  if (status == 3) GTEST_SKIP() << "threads start even with a 1 TB stack limit here";
  EXPECT_EQ(status, 4) << error;
  EXPECT_EQ(error.rfind("xhmap-grid-viewer: ", 0), 0u) << error;
}

}  // namespace
