# Camera and orientation maths shared by every layer: stereo intrinsics and
# Thales, roll and pitch, quaternions, the one pi, frame ids and the camera
# mounting transforms. Eigen and std only.
xhmap_add_library(NAME xhmap_geometry
  SOURCES frames.cpp orientation.cpp
  PUBLIC Eigen3::Eigen)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_geometry_test
    SOURCES frames_test.cpp orientation_test.cpp stereo_camera_test.cpp
    LIBRARIES xhmap_geometry)
endif()
