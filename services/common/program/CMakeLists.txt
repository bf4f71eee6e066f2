# What every program's main() shares: no exception ends it without a message
# and a documented exit status. Header only, std only.
add_library(xhmap_program INTERFACE)
target_include_directories(xhmap_program INTERFACE ${PROJECT_SOURCE_DIR})

# The command line of every program: CLI11 with the project's exit statuses
# and the options several programs share.
add_library(xhmap_command_line STATIC command_line.cpp)
target_link_libraries(xhmap_command_line PUBLIC xhmap_geometry CLI11::CLI11 PRIVATE xhmap_text)
xhmap_target_warnings(xhmap_command_line)

# What the programs that work through frames share: the progress display,
# and the options and reading of disparity files.
xhmap_add_library(NAME xhmap_progress SOURCES progress.cpp)
xhmap_add_library(NAME xhmap_disparity_options
  SOURCES disparity_options.cpp
  PUBLIC xhmap_command_line xhmap_disparity_io)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_program_test SOURCES guarded_main_test.cpp LIBRARIES xhmap_program)
  xhmap_add_gtest(NAME xhmap_command_line_test SOURCES command_line_test.cpp
                  LIBRARIES xhmap_command_line xhmap_test_support)
  xhmap_add_gtest(NAME xhmap_progress_test SOURCES progress_test.cpp LIBRARIES xhmap_progress)
endif()
