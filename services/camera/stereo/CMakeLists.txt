# Camera core: frame sources (synthetic scene, image files, video devices,
# disparity replay), rectification and StereoBM/SGBM matching into CV_32FC1
# disparities. No YAML and no DDS here; xhmap_camera_options reads the
# configuration.
add_library(xhmap_stereo STATIC
  camera_core.cpp
  disparity_pipeline.cpp
  disparity_replay_source.cpp
  file_sequence.cpp
  image_pair_source.cpp
  rectifier.cpp
  scene_source.cpp
  stereo_matcher.cpp
  video_source.cpp)
target_link_libraries(xhmap_stereo
  PUBLIC xhmap_geometry xhmap_scene xhmap_disparity_io
         OpenCV::core OpenCV::calib3d OpenCV::videoio
  PRIVATE OpenCV::imgproc OpenCV::imgcodecs)
xhmap_target_warnings(xhmap_stereo)

# Typed camera options from YAML (through config::Dictionary), including ROS
# camera_info calibration files.
add_library(xhmap_camera_options STATIC
  camera_info.cpp
  camera_options.cpp)
target_link_libraries(xhmap_camera_options
  PUBLIC xhmap_stereo xhmap_config
  PRIVATE xhmap_scene_options)
xhmap_target_warnings(xhmap_camera_options)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_stereo_test
    SOURCES
      camera_core_test.cpp
      disparity_pipeline_test.cpp
      disparity_replay_source_test.cpp
      file_sequence_test.cpp
      image_pair_source_test.cpp
      rectifier_test.cpp
      scene_source_test.cpp
      stereo_matcher_test.cpp
      video_source_test.cpp
    LIBRARIES xhmap_stereo OpenCV::imgproc OpenCV::imgcodecs)
  xhmap_add_gtest(NAME xhmap_camera_options_test
    SOURCES camera_info_test.cpp camera_options_test.cpp
    LIBRARIES xhmap_camera_options)
endif()

if(XHMAP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
