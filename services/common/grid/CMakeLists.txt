# The occupancy grid and the XH-map as data, shared by the obstacle core and
# clients: cell values and thresholds, grid layout, XH-map layout and counts.
# Pure: std only, no DDS and no generated message types.
xhmap_add_library(NAME xhmap_grid
  SOURCES occupancy_grid.cpp xh_map.cpp)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_grid_test
    SOURCES cell_values_test.cpp occupancy_grid_test.cpp xh_map_test.cpp
    LIBRARIES xhmap_grid)
endif()
