#ifndef XHMAP_PROGRAM_FAILURE_H_
#define XHMAP_PROGRAM_FAILURE_H_

#include <cstdio>
#include <string>

namespace xhmap::program {

// A failure a program reports and exits with.
struct Failure {
  int status;
  std::string message;
};

// Returns what 'body' returns; a Failure thrown by it is reported on
// standard error as "<program>: <message>" and gives its status.
template <typename Body>
int ReportingFailures(const char* program, Body&& body) {
  try {
    return body();
  } catch (const Failure& f) {
    std::fprintf(stderr, "%s: %s\n", program, f.message.c_str());
    return f.status;
  }
}

}  // namespace xhmap::program

#endif  // XHMAP_PROGRAM_FAILURE_H_
