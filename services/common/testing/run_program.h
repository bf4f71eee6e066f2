#ifndef XHMAP_TESTING_RUN_PROGRAM_H_
#define XHMAP_TESTING_RUN_PROGRAM_H_

#include <string>

namespace xhmap::testing {

// What a program run wrote and how it ended.
struct ProgramRun {
  int status = -1;  // exit status, -1 when a signal ended it
  std::string out;  // standard output
  std::string err;  // standard error
};

// Runs 'binary' with 'args' (a shell word list), standard input empty.
ProgramRun RunProgram(const std::string& binary, const std::string& args);

// The status RunWithoutThreads() returns when the stack limit cannot be raised.
constexpr int kCannotLimit = 99;

// Runs 'binary' with 'args' under a stack limit of about 1 TB, so that no
// thread stack can be mapped; returns its exit status (-1 when a signal ended
// it) and its standard error.
int RunWithoutThreads(const std::string& binary, const std::string& args, std::string* error);

}  // namespace xhmap::testing

#endif  // XHMAP_TESTING_RUN_PROGRAM_H_
