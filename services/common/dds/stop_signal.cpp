#include "services/common/dds/stop_signal.h"

#include <pthread.h>
#include <signal.h>

namespace xhmap::dds {
namespace {

sigset_t StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

StopSignal::StopSignal() {
  // A signal ignored at start (as for 'cmd &' in a non-interactive shell)
  // would be discarded even while blocked, so restore the default first.
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  const sigset_t set = StopSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  waiter_ = std::thread([this] {
    const sigset_t set = StopSignals();
    int sig = 0;
    while (!stopped_.load()) {
      if (sigwait(&set, &sig) == 0) Stop();
    }
  });
}

StopSignal::~StopSignal() {
  if (!stopped_.load()) {
    Stop();
  }
  // Wake the waiter if it is still inside sigwait.
  pthread_kill(waiter_.native_handle(), SIGTERM);
  waiter_.join();
}

bool StopSignal::WaitFor(std::chrono::nanoseconds d) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, d, [this] { return stopped_.load(); });
}

void StopSignal::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_.exchange(true)) return;
  }
  cv_.notify_all();
  std::lock_guard<std::mutex> lock(callback_mutex_);
  if (on_stop_) on_stop_();
}

StopSignal::Registration StopSignal::OnStop(std::function<void()> f) {
  std::lock_guard<std::mutex> lock(callback_mutex_);
  on_stop_ = std::move(f);
  if (stopped_.load() && on_stop_) on_stop_();
  return Registration(this);
}

StopSignal::Registration& StopSignal::Registration::operator=(Registration&& other) noexcept {
  if (this != &other) {
    Reset();
    owner_ = other.owner_;
    other.owner_ = nullptr;
  }
  return *this;
}

void StopSignal::Registration::Reset() {
  if (owner_ == nullptr) return;
  std::lock_guard<std::mutex> lock(owner_->callback_mutex_);
  owner_->on_stop_ = nullptr;
  owner_ = nullptr;
}

}  // namespace xhmap::dds
