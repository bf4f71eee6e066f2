# Options of the file and device sources and the file sequences they read.
# No image codec and no video I/O here: the core and the configuration reader
# check these options without loading either. Position-independent because
# the camera's media module links it.
xhmap_add_library(NAME xhmap_stereo_media_options
  SOURCES file_sequence.cpp media_source_options.cpp
  PUBLIC xhmap_geometry xhmap_disparity_format xhmap_image_header OpenCV::core)
set_target_properties(xhmap_stereo_media_options PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Camera core: the synthetic-scene source, rectification and StereoBM/SGBM
# matching into CV_32FC1 disparities. File and device sources are reached
# through MediaSources (media_sources.h), so the core does not link OpenCV's
# imgcodecs or videoio. No YAML and no DDS here; xhmap_camera_options reads
# the configuration.
xhmap_add_library(NAME xhmap_stereo
  SOURCES camera_core.cpp camera_info.cpp disparity_pipeline.cpp rectifier.cpp scene_source.cpp
      stereo_matcher.cpp
  PUBLIC xhmap_geometry xhmap_scene xhmap_stereo_media_options xhmap_mcap OpenCV::core
         OpenCV::calib3d
  PRIVATE OpenCV::imgproc)

# The file and device sources: image pairs (imgcodecs), video devices
# (videoio) and disparity replay (disparity_io), with LinkedMediaSources().
# Position-independent because the camera's media module links it.
xhmap_add_library(NAME xhmap_stereo_media
  SOURCES disparity_replay_source.cpp image_pair_source.cpp linked_media_sources.cpp
      video_source.cpp
  PUBLIC xhmap_stereo_media_options OpenCV::core OpenCV::videoio
  PRIVATE xhmap_disparity_io OpenCV::imgproc OpenCV::imgcodecs)
set_target_properties(xhmap_stereo_media PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Typed camera options from YAML (through config::Dictionary), including ROS
# camera_info calibration files.
xhmap_add_library(NAME xhmap_camera_options
  SOURCES camera_info_options.cpp camera_options.cpp
  PUBLIC xhmap_stereo xhmap_config
  PRIVATE xhmap_scene_options)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_stereo_test
    SOURCES
      camera_core_test.cpp
      camera_info_test.cpp
      disparity_pipeline_test.cpp
      disparity_replay_source_test.cpp
      file_sequence_test.cpp
      image_pair_source_test.cpp
      rectifier_test.cpp
      scene_source_test.cpp
      stereo_matcher_test.cpp
      video_source_test.cpp
    LIBRARIES xhmap_stereo xhmap_stereo_media xhmap_disparity_io OpenCV::imgproc
              OpenCV::imgcodecs xhmap_test_support xhmap_scene_testing)
  xhmap_add_gtest(NAME xhmap_camera_options_test
    SOURCES camera_info_options_test.cpp camera_options_test.cpp
    LIBRARIES xhmap_camera_options xhmap_stereo_media xhmap_test_support)
endif()

if(XHMAP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# xhmap-match: the configured matcher on rectified pairs from files, written
# as PFM disparities (for xhmap-evaluate).
add_executable(xhmap-match match_main.cpp)
target_link_libraries(xhmap-match PRIVATE
  xhmap_camera_options xhmap_disparity_io xhmap_program xhmap_command_line OpenCV::imgcodecs)
xhmap_target_warnings(xhmap-match)
