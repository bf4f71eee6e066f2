// CountAllocations (services/common/testing/allocation_counter.h) for the
// sanitized build. AddressSanitizer owns malloc and operator new, so the
// counter cannot replace them as allocation_counter.cpp does; the build
// compiles this file in its place, which counts the same allocations
// through the sanitizer allocator's hooks.
#include <cstddef>

#include "services/common/testing/allocation_tally.h"

// From the sanitizer runtimes' allocator interface (declared here: GCC
// ships the runtime's symbol but not <sanitizer/allocator_interface.h>).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void* ptr, std::size_t size),
    void (*free_hook)(const volatile void* ptr));

namespace {

void OnMalloc(const volatile void*, std::size_t size) { xhmap::testing::internal::Tally(size); }

void OnFree(const volatile void*) {}

}  // namespace

// The runtime holds a few hooks and cannot remove one: installed once.
void xhmap::testing::internal::PrepareCounting() {
  static const bool installed = [] {
    __sanitizer_install_malloc_and_free_hooks(OnMalloc, OnFree);
    return true;
  }();
  static_cast<void>(installed);
}
