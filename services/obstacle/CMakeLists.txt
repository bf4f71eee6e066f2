add_subdirectory(xh)
add_subdirectory(ukf)
add_subdirectory(tracking)
add_subdirectory(evaluation)

# Edges of the obstacle service: validation of incoming DDS samples and
# conversion of pipeline results to messages.
xhmap_add_library(NAME xhmap_obstacle_conversions
  SOURCES obstacle_conversions.cpp tilt_history.cpp
  PUBLIC xhmap_xh xhmap_tracking xhmap_geometry xhmap_msgs OpenCV::core
  PRIVATE OpenCV::imgproc)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_obstacle_conversions_test
                  SOURCES obstacle_conversions_test.cpp tilt_history_test.cpp
                  LIBRARIES xhmap_obstacle_conversions)
endif()

# The service: options, the per-frame work (no DDS entities), the DDS node
# and main.
xhmap_add_library(NAME xhmap_obstacle_options
  SOURCES obstacle_options.cpp
  PUBLIC xhmap_xh xhmap_tracking xhmap_pictures
  PRIVATE xhmap_xh_options xhmap_tracking_options xhmap_config)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_obstacle_options_test SOURCES obstacle_options_test.cpp
                  LIBRARIES xhmap_obstacle_options xhmap_config xhmap_test_support)
endif()

xhmap_add_library(NAME xhmap_obstacle_frame
  SOURCES frame_processor.cpp
  PUBLIC xhmap_obstacle_conversions xhmap_pictures
  PRIVATE xhmap_grid_messages xhmap_service)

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

# xhmap-detect: the service's per-frame work offline, over disparity files
# or a recording. Its inputs, rows and command line are a library for tests.
xhmap_add_library(NAME xhmap_obstacle_detect
  SOURCES detect_command_line.cpp detect_inputs.cpp detect_output.cpp detect_recording.cpp
          offline_detector.cpp
  PUBLIC xhmap_obstacle_frame xhmap_obstacle_options xhmap_disparity_options xhmap_xh xhmap_mcap
         xhmap_dds
  PRIVATE xhmap_xh_pictures xhmap_pictures xhmap_command_line)

add_executable(xhmap-detect detect_main.cpp)
target_link_libraries(xhmap-detect PRIVATE
  xhmap_obstacle_detect xhmap_xh_options xhmap_config xhmap_progress xhmap_program)
xhmap_target_warnings(xhmap-detect)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_obstacle_detect_test
                  SOURCES detect_command_line_test.cpp detect_inputs_test.cpp
                          detect_output_test.cpp detect_recording_test.cpp
                  LIBRARIES xhmap_obstacle_detect xhmap_test_support)
  # Runs the built program on files written by the test, and on shared/data
  # when it is there.
  xhmap_add_gtest(NAME xhmap_detect_main_test
                  SOURCES detect_main_test.cpp detect_data_test.cpp
                  LIBRARIES xhmap_xh_options xhmap_disparity_io xhmap_test_support OpenCV::imgcodecs)
  add_dependencies(xhmap_detect_main_test xhmap-detect xhmap-calibrate)
  target_compile_definitions(xhmap_detect_main_test PRIVATE
    XHMAP_DETECT_BINARY="$<TARGET_FILE:xhmap-detect>"
    XHMAP_CALIBRATE_BINARY="$<TARGET_FILE:xhmap-calibrate>"
    XHMAP_CONFIG_DIR="${XHMAP_CONFIG_DIR}")
endif()
