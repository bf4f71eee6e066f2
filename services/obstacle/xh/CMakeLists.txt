# XH-map obstacle core: roll compensation, floor removal, height band,
# XH-map, occupancy grid and obstacle extraction, floor calibration.
# Pure library: OpenCV core and plain data only.
add_library(xhmap_xh STATIC
  floor_calibration.cpp
  floor_removal.cpp
  height_band.cpp
  obstacle_extraction.cpp
  occupancy_grid.cpp
  pipeline.cpp
  roll_compensation.cpp
  xh_map.cpp
  xh_stage.cpp)
target_link_libraries(xhmap_xh PUBLIC xhmap_geometry OpenCV::core)
xhmap_target_warnings(xhmap_xh)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_xh_test
    SOURCES
      floor_removal_test.cpp
      height_band_test.cpp
      roll_compensation_test.cpp
      xh_map_test.cpp
      xh_stage_test.cpp
    LIBRARIES xhmap_xh)
endif()
