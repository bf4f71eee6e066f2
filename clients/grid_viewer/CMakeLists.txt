xhmap_add_library(NAME xhmap_grid_text SOURCES grid_text.cpp PUBLIC xhmap_grid)

# PNG snapshots of received grids, XH-maps and tracks.
xhmap_add_library(NAME xhmap_grid_snapshots
  SOURCES snapshots.cpp
  PUBLIC xhmap_grid xhmap_pictures xhmap_grid_text xhmap_msgs)

add_executable(xhmap-grid-viewer grid_viewer_main.cpp)
target_link_libraries(xhmap-grid-viewer
  PRIVATE xhmap_grid_text xhmap_grid_snapshots xhmap_grid_messages xhmap_dds xhmap_msgs
          xhmap_program xhmap_command_line)
xhmap_target_warnings(xhmap-grid-viewer)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_grid_text_test SOURCES grid_text_test.cpp LIBRARIES xhmap_grid_text)
  xhmap_add_gtest(NAME xhmap_grid_snapshots_test SOURCES snapshots_test.cpp
                  LIBRARIES xhmap_grid_snapshots)
  # Runs the built program.
  xhmap_add_gtest(NAME xhmap_grid_viewer_main_test SOURCES grid_viewer_main_test.cpp LIBRARIES xhmap_test_support)
  add_dependencies(xhmap_grid_viewer_main_test xhmap-grid-viewer)
  target_compile_definitions(xhmap_grid_viewer_main_test PRIVATE
    XHMAP_GRID_VIEWER_BINARY="$<TARGET_FILE:xhmap-grid-viewer>")
endif()
