#include "services/common/testing/text_assertions.h"

namespace xhmap::testing {

::testing::AssertionResult Contains(const std::string& text,
                                    std::initializer_list<std::string> parts) {
  for (const std::string& part : parts) {
    if (text.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "'" << part << "' not in '" << text << "'";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace xhmap::testing
