// Runs the built xhmap-grid-demo where it cannot start a thread.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace {

constexpr int kCannotLimit = 99;

// Runs the program with 'args' under a stack limit of about 1 TB, so that
// no thread stack can be mapped; returns its exit status (-1 when a signal
// ended it) and its standard error.
int RunWithoutThreads(const std::string& args, std::string* error) {
  const std::string error_path =
      ::testing::TempDir() + "/xhmap_grid_demo_" + std::to_string(::getpid()) + ".err";
  const std::string command = "ulimit -s 1000000000 2>/dev/null || exit " +
                              std::to_string(kCannotLimit) + "; exec " + XHMAP_GRID_DEMO_BINARY +
                              " " + args + " > /dev/null 2> " + error_path;
  const int status = std::system(command.c_str());
  std::ostringstream text;
  text << std::ifstream(error_path).rdbuf();
  *error = text.str();
  std::remove(error_path.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(GridDemoMainTest, AnErrorBeforeDdsEndsWithStatus4AndAMessage) {
  std::string error;
  const int status = RunWithoutThreads("--domain 231 --frames 1 --rate 100", &error);
  if (status == kCannotLimit) GTEST_SKIP() << "the stack limit cannot be raised here";
  if (status == 0) GTEST_SKIP() << "threads start even with a 1 TB stack limit here";
  EXPECT_EQ(status, 4) << error;
  EXPECT_EQ(error.rfind("xhmap-grid-demo: ", 0), 0u) << error;
}

}  // namespace
