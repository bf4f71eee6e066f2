#include "services/common/program/guarded_main.h"

#include <new>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace xhmap::program {
namespace {

constexpr int kFailure = 7;

// Runs GuardedMain on 'body'; returns its status and what it wrote to stderr.
template <typename Body>
int Guarded(Body body, std::string* error) {
  ::testing::internal::CaptureStderr();
  const int status = GuardedMain("xhmap-test", kFailure, body);
  *error = ::testing::internal::GetCapturedStderr();
  return status;
}

TEST(GuardedMainTest, PassesTheBodysStatusOn) {
  std::string error;
  EXPECT_EQ(Guarded([] { return 0; }, &error), 0);
  EXPECT_EQ(Guarded([] { return 3; }, &error), 3);
  EXPECT_EQ(error, "");
}

TEST(GuardedMainTest, OutOfMemoryIsReported) {
  std::string error;
  EXPECT_EQ(Guarded([]() -> int { throw std::bad_alloc(); }, &error), kFailure);
  EXPECT_EQ(error, "xhmap-test: out of memory\n");
}

TEST(GuardedMainTest, AnyStandardExceptionIsReportedWithItsMessage) {
  std::string error;
  EXPECT_EQ(Guarded([]() -> int { throw std::runtime_error("disk on fire"); }, &error), kFailure);
  EXPECT_EQ(error, "xhmap-test: disk on fire\n");
  EXPECT_EQ(Guarded([]() -> int { throw std::length_error("vector too long"); }, &error), kFailure);
  EXPECT_EQ(error, "xhmap-test: vector too long\n");
}

TEST(GuardedMainTest, ExceptionsOfOtherTypesAreReported) {
  std::string error;
  EXPECT_EQ(Guarded([]() -> int { throw 42; }, &error), kFailure);
  EXPECT_EQ(error, "xhmap-test: unexpected error (an exception that is not a std::exception)\n");
}

}  // namespace
}  // namespace xhmap::program
