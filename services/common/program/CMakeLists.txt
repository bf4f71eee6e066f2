# What every program's main() shares: no exception ends it without a message
# and a documented exit status. Header only, std only.
add_library(xhmap_program INTERFACE)
target_include_directories(xhmap_program INTERFACE ${PROJECT_SOURCE_DIR})

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_program_test SOURCES guarded_main_test.cpp LIBRARIES xhmap_program)
endif()
