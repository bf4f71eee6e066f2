add_subdirectory(core)

# The tilt service: the core's source and estimator behind a DDS node.
xhmap_add_library(NAME xhmap_tilt_conversions
  SOURCES tilt_conversions.cpp
  PUBLIC xhmap_tilt xhmap_tilt_options xhmap_service xhmap_msgs)

add_executable(xhmap-tilt tilt_main.cpp tilt_node.cpp)
target_link_libraries(xhmap-tilt PRIVATE xhmap_tilt_conversions xhmap_tilt_options xhmap_service)
xhmap_target_warnings(xhmap-tilt)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_tilt_conversions_test SOURCES tilt_conversions_test.cpp
                  LIBRARIES xhmap_tilt_conversions)
endif()
