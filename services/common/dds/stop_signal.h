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
  // Keeps a callback registered with OnStop; unregisters it when destroyed,
  // after any call of it in progress has returned. Whatever the callback
  // uses must outlive the Registration.
  class Registration {
   public:
    Registration() = default;
    explicit Registration(StopSignal* owner) : owner_(owner) {}
    ~Registration() { Reset(); }
    Registration(Registration&& other) noexcept : owner_(other.owner_) { other.owner_ = nullptr; }
    Registration& operator=(Registration&& other) noexcept;
    Registration(const Registration&) = delete;
    Registration& operator=(const Registration&) = delete;
    void Reset();

   private:
    StopSignal* owner_ = nullptr;
  };

  // 'f' is called once when a stop is requested (from the thread that
  // requests it; at once if one already was), as long as the returned
  // Registration lives. One callback at a time: a new one replaces the old.
  [[nodiscard]] Registration OnStop(std::function<void()> f);

 private:
  std::atomic<bool> stopped_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  // Guards on_stop_ and is held while it runs, so unregistering waits for
  // a call in progress.
  std::mutex callback_mutex_;
  std::function<void()> on_stop_;
  std::thread waiter_;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_STOP_SIGNAL_H_
