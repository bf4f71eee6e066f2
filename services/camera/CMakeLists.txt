add_subdirectory(scene)
add_subdirectory(stereo)

# The camera service: the stereo core behind a DDS node.
add_library(xhmap_camera_conversions STATIC camera_conversions.cpp)
target_link_libraries(xhmap_camera_conversions PUBLIC xhmap_stereo xhmap_service xhmap_msgs)
xhmap_target_warnings(xhmap_camera_conversions)

add_library(xhmap_camera_service_options STATIC camera_service_options.cpp)
target_link_libraries(xhmap_camera_service_options PUBLIC xhmap_config xhmap_geometry)
xhmap_target_warnings(xhmap_camera_service_options)

add_executable(xhmap-camera camera_main.cpp camera_node.cpp)
target_link_libraries(xhmap-camera PRIVATE xhmap_camera_conversions xhmap_camera_options
                                           xhmap_camera_service_options xhmap_service)
xhmap_target_warnings(xhmap-camera)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_camera_conversions_test SOURCES camera_conversions_test.cpp
                  LIBRARIES xhmap_camera_conversions)
endif()
