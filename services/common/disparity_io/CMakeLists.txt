# Reading and writing disparity maps: 8-bit PNG/PGM, 16-bit PNG (plain with a
# scale, or KITTI's value / 256) and PFM.
add_library(xhmap_disparity_io STATIC disparity_io.cpp)
target_link_libraries(xhmap_disparity_io
  PUBLIC xhmap_geometry OpenCV::core
  PRIVATE OpenCV::imgcodecs)
xhmap_target_warnings(xhmap_disparity_io)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_disparity_io_test
    SOURCES disparity_io_test.cpp
    LIBRARIES xhmap_disparity_io OpenCV::imgcodecs)
endif()
