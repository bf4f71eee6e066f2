#ifndef XHMAP_TESTING_ALLOCATION_TALLY_H_
#define XHMAP_TESTING_ALLOCATION_TALLY_H_

// Inside the allocation counter only: the tally that CountAllocations
// reads, fed by one of two front ends. allocation_counter.cpp replaces the
// allocation functions; tests/sanitizers/allocation_counter_hooks.cpp, for
// a sanitized build whose runtime owns them, uses the allocator's hooks.

#include <cstddef>

namespace xhmap::testing::internal {

// One allocation of 'size' bytes, counted while a CountAllocations lives.
void Tally(std::size_t size);

// Defined by the front end: what must happen before the first count.
void PrepareCounting();

}  // namespace xhmap::testing::internal

#endif  // XHMAP_TESTING_ALLOCATION_TALLY_H_
