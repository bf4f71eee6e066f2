#ifndef XHMAP_DDS_STOP_SIGNAL_H_
#define XHMAP_DDS_STOP_SIGNAL_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace xhmap::dds {

// Turns SIGINT and SIGTERM into a stop request. Construct it first in main,
// before any thread starts: it blocks both signals in the calling thread
// (threads created later inherit that) and waits for them on a thread of its
// own, so no code runs in signal context.
class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  bool stopped() const { return stopped_.load(); }
  // Sleeps up to 'd'; returns true as soon as a stop is requested.
  bool WaitFor(std::chrono::nanoseconds d);
  // Requests a stop as a signal would (also used by tests and on errors).
  void Stop();
  // Called once, from the signal thread, when a stop is requested.
  void OnStop(std::function<void()> f);

 private:
  std::atomic<bool> stopped_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::function<void()> on_stop_;
  std::thread waiter_;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_STOP_SIGNAL_H_
