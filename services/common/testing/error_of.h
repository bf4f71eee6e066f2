#ifndef XHMAP_TESTING_ERROR_OF_H_
#define XHMAP_TESTING_ERROR_OF_H_

#include <string>
#include <utility>

namespace xhmap::testing {

// Runs 'f' and returns the message of the exception of type E it throws, or
// "" when it throws none. Exceptions of other types pass through, so a test
// sees the wrong kind of error as a failure rather than as a message.
template <typename E, typename F>
std::string ErrorOf(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

}  // namespace xhmap::testing

#endif  // XHMAP_TESTING_ERROR_OF_H_
