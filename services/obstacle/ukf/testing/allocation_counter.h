#ifndef XHMAP_UKF_TESTING_ALLOCATION_COUNTER_H_
#define XHMAP_UKF_TESTING_ALLOCATION_COUNTER_H_

namespace xhmap::ukf::testing {

// Number of calls to the global operator new (every form) so far in this
// program. Linking the counter replaces the global allocation functions, so
// only test programs link it.
long AllocationCount();

}  // namespace xhmap::ukf::testing

#endif  // XHMAP_UKF_TESTING_ALLOCATION_COUNTER_H_
