// CountAllocations (services/common/testing/allocation_counter.h) for the
// sanitized build. AddressSanitizer owns malloc and operator new, so the
// counter cannot replace them as allocation_counter.cpp does; the build
// compiles this file in its place, which counts the same allocations
// through the sanitizer allocator's hooks.
#include <atomic>
#include <cstddef>

#include "services/common/testing/allocation_counter.h"

// From the sanitizer runtimes' allocator interface (declared here: GCC
// ships the runtime's symbol but not <sanitizer/allocator_interface.h>).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void* ptr, std::size_t size),
    void (*free_hook)(const volatile void* ptr));

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
std::atomic<std::size_t> g_largest{0};

void OnMalloc(const volatile void*, std::size_t size) {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  std::size_t largest = g_largest.load(std::memory_order_relaxed);
  while (size > largest && !g_largest.compare_exchange_weak(largest, size)) {
  }
}

void OnFree(const volatile void*) {}

// The runtime holds a few hooks and cannot remove one: installed once.
void InstallHooks() {
  static const bool installed = [] {
    __sanitizer_install_malloc_and_free_hooks(OnMalloc, OnFree);
    return true;
  }();
  static_cast<void>(installed);
}

}  // namespace

namespace xhmap::testing {

CountAllocations::CountAllocations() {
  InstallHooks();
  g_allocations = 0;
  g_largest = 0;
  g_counting = true;
}

CountAllocations::~CountAllocations() { g_counting = false; }

long CountAllocations::count() const { return g_allocations.load(); }

std::size_t CountAllocations::largest_bytes() const { return g_largest.load(); }

}  // namespace xhmap::testing
