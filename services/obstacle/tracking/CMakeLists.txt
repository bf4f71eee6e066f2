# Multi-obstacle tracking with one UKF per obstacle (constant velocity or position).
xhmap_add_library(NAME xhmap_tracking SOURCES assignment.cpp occlusion.cpp track_filter.cpp tracker.cpp PUBLIC xhmap_ukf)

# TrackerOptions from a configuration file section.
xhmap_add_library(NAME xhmap_tracking_options
  SOURCES tracker_options.cpp
  PUBLIC xhmap_tracking xhmap_config)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_tracking_test
    SOURCES assignment_test.cpp occlusion_test.cpp tracker_constant_position_test.cpp tracker_test.cpp
    LIBRARIES xhmap_tracking xhmap_allocation_counter)
  xhmap_add_gtest(NAME xhmap_tracking_options_test
    SOURCES tracker_options_test.cpp
    LIBRARIES xhmap_tracking_options xhmap_test_support)
endif()
