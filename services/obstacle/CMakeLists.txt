add_subdirectory(xh)
add_subdirectory(ukf)
add_subdirectory(tracking)

# Edges of the obstacle service: validation of incoming DDS samples and
# conversion of pipeline results to messages.
add_library(xhmap_obstacle_conversions STATIC obstacle_conversions.cpp tilt_history.cpp)
target_include_directories(xhmap_obstacle_conversions PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_obstacle_conversions
  PUBLIC xhmap_xh xhmap_tracking xhmap_geometry xhmap_msgs OpenCV::core PRIVATE OpenCV::imgproc)
xhmap_target_warnings(xhmap_obstacle_conversions)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_obstacle_conversions_test
                  SOURCES obstacle_conversions_test.cpp tilt_history_test.cpp
                  LIBRARIES xhmap_obstacle_conversions)
endif()

# The service: options, the per-frame work (no DDS entities), the DDS node
# and main.
add_library(xhmap_obstacle_options STATIC obstacle_options.cpp)
target_include_directories(xhmap_obstacle_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_obstacle_options
  PUBLIC xhmap_xh xhmap_tracking PRIVATE xhmap_xh_options xhmap_tracking_options xhmap_config)
xhmap_target_warnings(xhmap_obstacle_options)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_obstacle_options_test SOURCES obstacle_options_test.cpp
                  LIBRARIES xhmap_obstacle_options xhmap_config xhmap_test_support)
endif()

add_library(xhmap_obstacle_frame STATIC frame_processor.cpp)
target_include_directories(xhmap_obstacle_frame PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_obstacle_frame
  PUBLIC xhmap_obstacle_conversions PRIVATE xhmap_grid_messages xhmap_service)
xhmap_target_warnings(xhmap_obstacle_frame)

if(BUILD_TESTING)
  # Replaces the global allocation functions to count them; test only.
  xhmap_add_gtest(NAME xhmap_obstacle_frame_test
                  SOURCES frame_processor_test.cpp
                  LIBRARIES xhmap_obstacle_frame xhmap_service xhmap_allocation_counter)
endif()

add_executable(xhmap-obstacles obstacle_main.cpp obstacle_node.cpp)
target_link_libraries(xhmap-obstacles PRIVATE
  xhmap_obstacle_frame xhmap_obstacle_options xhmap_xh_options xhmap_service)
xhmap_target_warnings(xhmap-obstacles)
