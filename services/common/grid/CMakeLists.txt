# The occupancy grid and the XH-map as data, shared by the obstacle core and
# clients: cell values and thresholds, grid layout, XH-map layout and counts.
# Pure: std only, no DDS and no generated message types.
add_library(xhmap_grid STATIC occupancy_grid.cpp xh_map.cpp)
target_include_directories(xhmap_grid PUBLIC ${PROJECT_SOURCE_DIR})
xhmap_target_warnings(xhmap_grid)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_grid_test
    SOURCES cell_values_test.cpp occupancy_grid_test.cpp xh_map_test.cpp
    LIBRARIES xhmap_grid)
endif()
