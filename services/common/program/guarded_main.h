#ifndef XHMAP_PROGRAM_GUARDED_MAIN_H_
#define XHMAP_PROGRAM_GUARDED_MAIN_H_

#include <cstdio>
#include <exception>
#include <new>

namespace xhmap::program {

// Returns what 'body' returns: a program's exit status. Whatever escapes
// 'body' (std::bad_alloc, any std::exception, anything else) would end the
// program through std::terminate; here it is reported on standard error as
// "<program>: <what>" and gives 'failure_status' instead. Reports with
// stdio, which needs no allocation, so out of memory can still be said.
template <typename Body>
int GuardedMain(const char* program, int failure_status, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory\n", program);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: unexpected error (an exception that is not a std::exception)\n",
                 program);
  }
  return failure_status;
}

}  // namespace xhmap::program

#endif  // XHMAP_PROGRAM_GUARDED_MAIN_H_
