#ifndef XHMAP_TESTING_ALLOCATION_COUNTER_H_
#define XHMAP_TESTING_ALLOCATION_COUNTER_H_

#include <cstddef>

namespace xhmap::testing {

// Counts heap allocations while it lives: the global operator new (every
// form) and the C allocation functions (malloc, calloc, realloc, memalign,
// aligned_alloc, posix_memalign), which OpenCV and C libraries call
// directly. Linking the counter replaces those functions for the whole
// program, so only test programs link it (target xhmap_allocation_counter).
// One counter at a time.
class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

  // Allocations since construction.
  long count() const;
  // The largest single allocation since construction [bytes].
  std::size_t largest_bytes() const;
};

}  // namespace xhmap::testing

#endif  // XHMAP_TESTING_ALLOCATION_COUNTER_H_
