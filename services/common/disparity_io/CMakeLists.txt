# All three libraries are position-independent: the camera's media module (a
# shared object loaded at run time) links them.

# Disparity file format names, without any image codec: what options need.
add_library(xhmap_disparity_format STATIC disparity_format.cpp)
target_include_directories(xhmap_disparity_format PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(xhmap_disparity_format PROPERTIES POSITION_INDEPENDENT_CODE ON)
xhmap_target_warnings(xhmap_disparity_format)

# Image file headers read without decoding (no codec either): the size check
# every file reader makes before it allocates.
add_library(xhmap_image_header STATIC image_header.cpp)
target_include_directories(xhmap_image_header PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(xhmap_image_header PROPERTIES POSITION_INDEPENDENT_CODE ON)
xhmap_target_warnings(xhmap_image_header)

# Reading and writing disparity maps: 8-bit PNG/PGM, 16-bit PNG (plain with a
# scale, or KITTI's value / 256) and PFM.
add_library(xhmap_disparity_io STATIC disparity_io.cpp)
target_include_directories(xhmap_disparity_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_disparity_io
  PUBLIC xhmap_disparity_format xhmap_image_header OpenCV::core
  PRIVATE OpenCV::imgcodecs)
set_target_properties(xhmap_disparity_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
xhmap_target_warnings(xhmap_disparity_io)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_disparity_io_test
    SOURCES disparity_io_test.cpp image_header_test.cpp
    LIBRARIES xhmap_disparity_io xhmap_test_support OpenCV::imgcodecs)
endif()
