add_subdirectory(xh)
add_subdirectory(ukf)
add_subdirectory(tracking)

# Edges of the obstacle service: validation of incoming DDS samples and
# conversion of pipeline results to messages.
add_library(xhmap_obstacle_conversions STATIC obstacle_conversions.cpp)
target_link_libraries(xhmap_obstacle_conversions PUBLIC xhmap_xh xhmap_msgs xhmap_tilt OpenCV::core)
xhmap_target_warnings(xhmap_obstacle_conversions)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_obstacle_conversions_test SOURCES obstacle_conversions_test.cpp
                  LIBRARIES xhmap_obstacle_conversions)
endif()
