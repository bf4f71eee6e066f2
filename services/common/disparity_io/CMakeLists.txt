# All three libraries are position-independent: the camera's media module (a
# shared object loaded at run time) links them.

# Disparity file format names, without any image codec: what options need.
xhmap_add_library(NAME xhmap_disparity_format
  SOURCES disparity_format.cpp)
set_target_properties(xhmap_disparity_format PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Image file headers read without decoding (no codec either): the size check
# every file reader makes before it allocates.
xhmap_add_library(NAME xhmap_image_header
  SOURCES image_header.cpp)
set_target_properties(xhmap_image_header PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Reading and writing disparity maps: 8-bit PNG/PGM, 16-bit PNG (plain with a
# scale, or KITTI's value / 256) and PFM.
xhmap_add_library(NAME xhmap_disparity_io
  SOURCES disparity_io.cpp
  PUBLIC xhmap_disparity_format xhmap_image_header OpenCV::core
  PRIVATE OpenCV::imgcodecs)
set_target_properties(xhmap_disparity_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_disparity_io_test
    SOURCES disparity_io_test.cpp image_header_test.cpp
    LIBRARIES xhmap_disparity_io xhmap_test_support OpenCV::imgcodecs)
endif()
