add_executable(xhmap-grid-demo grid_demo_main.cpp)
target_link_libraries(xhmap-grid-demo PRIVATE xhmap_dds xhmap_msgs xhmap_program xhmap_command_line)
xhmap_target_warnings(xhmap-grid-demo)

if(BUILD_TESTING)
  # Runs the built program.
  xhmap_add_gtest(NAME xhmap_grid_demo_main_test SOURCES grid_demo_main_test.cpp LIBRARIES xhmap_test_support)
  add_dependencies(xhmap_grid_demo_main_test xhmap-grid-demo)
  target_compile_definitions(xhmap_grid_demo_main_test PRIVATE
    XHMAP_GRID_DEMO_BINARY="$<TARGET_FILE:xhmap-grid-demo>")
endif()
