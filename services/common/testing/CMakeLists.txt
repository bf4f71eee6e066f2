# Test support. The allocation counter replaces the program's allocation
# functions, so only test programs link it.
add_library(xhmap_allocation_counter OBJECT allocation_counter.cpp)
target_link_libraries(xhmap_allocation_counter PUBLIC xhmap_geometry)
xhmap_target_warnings(xhmap_allocation_counter)
