#ifndef XHMAP_TESTING_TEXT_ASSERTIONS_H_
#define XHMAP_TESTING_TEXT_ASSERTIONS_H_

#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

namespace xhmap::testing {

// Success when 'text' contains every one of 'parts'; otherwise names the
// first part missing.
::testing::AssertionResult Contains(const std::string& text,
                                    std::initializer_list<std::string> parts);

}  // namespace xhmap::testing

#endif  // XHMAP_TESTING_TEXT_ASSERTIONS_H_
