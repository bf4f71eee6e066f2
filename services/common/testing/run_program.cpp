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
namespace {

// A file name for the output of 'binary' unique to this process.
std::string OutputPath(const std::string& binary, const std::string& suffix) {
  return ::testing::TempDir() + "/" + std::filesystem::path(binary).filename().string() + "_" +
         std::to_string(::getpid()) + suffix;
}

// The text of 'path', which is then removed.
std::string TakeFile(const std::string& path) {
  std::ostringstream text;
  text << std::ifstream(path).rdbuf();
  std::remove(path.c_str());
  return text.str();
}

}  // namespace

ProgramRun RunProgram(const std::string& binary, const std::string& args) {
  const std::string out_path = OutputPath(binary, ".out");
  const std::string err_path = OutputPath(binary, ".err");
  const std::string command =
      binary + " " + args + " < /dev/null > " + out_path + " 2> " + err_path;
  const int status = std::system(command.c_str());
  ProgramRun run;
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = TakeFile(out_path);
  run.err = TakeFile(err_path);
  return run;
}

int RunWithoutThreads(const std::string& binary, const std::string& args, std::string* error) {
  const std::string error_path = OutputPath(binary, ".err");
  const std::string command = "ulimit -s 1000000000 2>/dev/null || exit " +
                              std::to_string(kCannotLimit) + "; exec " + binary + " " + args +
                              " > /dev/null 2> " + error_path;
  const int status = std::system(command.c_str());
  *error = TakeFile(error_path);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace xhmap::testing
