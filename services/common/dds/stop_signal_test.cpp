#include "services/common/dds/stop_signal.h"

#include <atomic>
#include <memory>
#include <thread>

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

namespace xhmap::dds {
namespace {

TEST(StopSignalTest, CallsTheRegisteredCallbackOnStop) {
  StopSignal stop;
  int calls = 0;
  const auto registration = stop.OnStop([&calls] { ++calls; });
  stop.Stop();
  stop.Stop();
  EXPECT_TRUE(stop.stopped());
  EXPECT_EQ(calls, 1);
}

TEST(StopSignalTest, NeverCallsACallbackWhoseRegistrationIsGone) {
  // The shape of a service: the signal outlives the node that registered
  // a callback on its members; the node is gone when the signal stops.
  auto calls = std::make_shared<int>(0);
  {
    StopSignal stop;
    {
      auto node = std::make_unique<int>(0);
      const auto registration = stop.OnStop([calls, p = node.get()] {
        ++*p;  // would touch the destroyed node
        ++*calls;
      });
    }
    stop.Stop();
  }  // and the destructor stops again
  EXPECT_EQ(*calls, 0);
}

TEST(StopSignalTest, CallsAtOnceWhenAlreadyStopped) {
  StopSignal stop;
  stop.Stop();
  int calls = 0;
  const auto registration = stop.OnStop([&calls] { ++calls; });
  EXPECT_EQ(calls, 1);
}

TEST(StopSignalTest, UnregisteringWaitsForACallInProgress) {
  StopSignal stop;
  std::atomic<bool> inside{false}, release{false}, finished{false};
  auto registration = std::make_unique<StopSignal::Registration>(stop.OnStop([&] {
    inside = true;
    while (!release) std::this_thread::yield();
    finished = true;
  }));
  std::thread stopper([&] { stop.Stop(); });
  while (!inside) std::this_thread::yield();
  std::atomic<bool> reset{false};
  std::thread unregister([&] {
    registration.reset();
    reset = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(reset);  // still inside the callback
  release = true;
  unregister.join();
  stopper.join();
  EXPECT_TRUE(finished);
  EXPECT_TRUE(reset);
}

TEST(StopSignalTest, SigtermRequestsAStop) {
  StopSignal stop;
  std::atomic<int> calls{0};
  const auto registration = stop.OnStop([&calls] { ++calls; });
  kill(getpid(), SIGTERM);
  EXPECT_TRUE(stop.WaitFor(std::chrono::seconds(5)));
  // The callback runs on the signal thread just after the stop is flagged.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (calls == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace xhmap::dds
