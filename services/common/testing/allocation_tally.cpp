#include "services/common/testing/allocation_tally.h"

#include <atomic>

#include "services/common/testing/allocation_counter.h"

namespace xhmap::testing {
namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
std::atomic<std::size_t> g_largest{0};

}  // namespace

void internal::Tally(std::size_t size) {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  std::size_t largest = g_largest.load(std::memory_order_relaxed);
  while (size > largest && !g_largest.compare_exchange_weak(largest, size)) {
  }
}

CountAllocations::CountAllocations() {
  internal::PrepareCounting();
  g_allocations = 0;
  g_largest = 0;
  g_counting = true;
}

CountAllocations::~CountAllocations() { g_counting = false; }

long CountAllocations::count() const { return g_allocations.load(); }

std::size_t CountAllocations::largest_bytes() const { return g_largest.load(); }

}  // namespace xhmap::testing
