# Test support. The allocation counter replaces the program's allocation
# functions, so only test programs link it.
add_library(xhmap_allocation_counter OBJECT allocation_tally.cpp allocation_counter.cpp)
target_include_directories(xhmap_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
xhmap_target_warnings(xhmap_allocation_counter)

# Helpers that test programs share: running a built program and checking its
# command line, text assertions, temporary folders and exception messages
# (error_of.h).
xhmap_add_library(NAME xhmap_test_support
  SOURCES command_line_checks.cpp run_program.cpp temp_dir.cpp text_assertions.cpp
  PUBLIC GTest::gtest)
