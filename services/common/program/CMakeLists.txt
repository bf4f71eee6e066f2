# What every program's main() shares: no exception ends it without a message
# and a documented exit status. Header only, std only.
add_library(xhmap_program INTERFACE)
target_link_libraries(xhmap_program INTERFACE xhmap_geometry)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_program_test SOURCES guarded_main_test.cpp LIBRARIES xhmap_program)
endif()
