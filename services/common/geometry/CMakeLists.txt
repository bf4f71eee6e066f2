# Camera and orientation maths shared by every layer: stereo intrinsics and
# Thales, roll and pitch, quaternions, the one pi, frame ids and the camera
# mounting transforms. Eigen and std only.
add_library(xhmap_geometry STATIC frames.cpp orientation.cpp)
target_include_directories(xhmap_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_geometry PUBLIC Eigen3::Eigen)
xhmap_target_warnings(xhmap_geometry)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_geometry_test
    SOURCES frames_test.cpp orientation_test.cpp stereo_camera_test.cpp
    LIBRARIES xhmap_geometry)
endif()
