#ifndef XHMAP_TESTING_RUN_PROGRAM_H_
#define XHMAP_TESTING_RUN_PROGRAM_H_

#include <string>

namespace xhmap::testing {

// The status RunWithoutThreads() returns when the stack limit cannot be raised.
constexpr int kCannotLimit = 99;

// Runs 'binary' with 'args' under a stack limit of about 1 TB, so that no
// thread stack can be mapped; returns its exit status (-1 when a signal ended
// it) and its standard error.
int RunWithoutThreads(const std::string& binary, const std::string& args, std::string* error);

}  // namespace xhmap::testing

#endif  // XHMAP_TESTING_RUN_PROGRAM_H_
