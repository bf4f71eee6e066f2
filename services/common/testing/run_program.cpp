#include "services/common/testing/run_program.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace xhmap::testing {

int RunWithoutThreads(const std::string& binary, const std::string& args, std::string* error) {
  const std::string error_path = ::testing::TempDir() + "/" +
                                 std::filesystem::path(binary).filename().string() + "_" +
                                 std::to_string(::getpid()) + ".err";
  const std::string command = "ulimit -s 1000000000 2>/dev/null || exit " +
                              std::to_string(kCannotLimit) + "; exec " + binary + " " + args +
                              " > /dev/null 2> " + error_path;
  const int status = std::system(command.c_str());
  std::ostringstream text;
  text << std::ifstream(error_path).rdbuf();
  *error = text.str();
  std::remove(error_path.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace xhmap::testing
