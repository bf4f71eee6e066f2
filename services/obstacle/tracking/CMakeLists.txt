# Multi-obstacle tracking with one constant-velocity UKF per obstacle.
add_library(xhmap_tracking STATIC
  assignment.cpp
  tracker.cpp)
target_include_directories(xhmap_tracking PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_tracking PUBLIC xhmap_ukf)
xhmap_target_warnings(xhmap_tracking)

# TrackerOptions from a configuration file section.
add_library(xhmap_tracking_options STATIC tracker_options.cpp)
target_include_directories(xhmap_tracking_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_tracking_options PUBLIC xhmap_tracking xhmap_config)
xhmap_target_warnings(xhmap_tracking_options)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_tracking_test
    SOURCES assignment_test.cpp tracker_test.cpp
    LIBRARIES xhmap_tracking xhmap_allocation_counter)
  xhmap_add_gtest(NAME xhmap_tracking_options_test
    SOURCES tracker_options_test.cpp
    LIBRARIES xhmap_tracking_options xhmap_test_support)
endif()
