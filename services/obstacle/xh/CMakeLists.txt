# XH-map obstacle core: roll compensation, floor removal, height band,
# XH-map, occupancy grid and obstacle extraction, floor calibration.
# Pure library: OpenCV core and plain data only.
xhmap_add_library(NAME xhmap_xh
  SOURCES
    depth_fold.cpp
    evidence.cpp
    floor_calibration.cpp
    floor_line_fit.cpp
    floor_removal.cpp
    floor_roll.cpp
    ground_profile.cpp
    height_band.cpp
    obstacle_extraction.cpp
    occupancy_grid.cpp
    online_ground.cpp
    pipeline.cpp
    reference_xh_stage.cpp
    roll_compensation.cpp
    roll_fusion.cpp
    row_sampler.cpp
    xh_kernel_choice.cpp
    xh_kernels.cpp
    xh_kernels_avx2.cpp
    xh_kernels_avx512.cpp
    xh_kernels_portable.cpp
    xh_kernels_sse2.cpp
    v_disparity.cpp
    xh_map.cpp
    xh_stage.cpp
  PUBLIC xhmap_geometry xhmap_grid OpenCV::core)

# PNG pictures of the core's stages (removed floor, v-disparity); the grid
# and XH-map pictures are in services/common/pictures.
xhmap_add_library(NAME xhmap_xh_pictures
  SOURCES stage_pictures.cpp
  PUBLIC xhmap_xh xhmap_pictures
  PRIVATE OpenCV::imgproc)

# YAML options and floor calibration files, through the config Dictionary.
xhmap_add_library(NAME xhmap_xh_options SOURCES xh_options.cpp PUBLIC xhmap_xh xhmap_config)

# Floor calibration from disparity files of an empty floor.
add_executable(xhmap-calibrate calibrate_main.cpp)
target_link_libraries(xhmap-calibrate PRIVATE
  xhmap_xh_options xhmap_xh_pictures xhmap_disparity_options xhmap_progress xhmap_program
  xhmap_command_line)
xhmap_target_warnings(xhmap-calibrate)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_xh_test
    SOURCES
      depth_fold_test.cpp
      floor_calibration_test.cpp
      floor_line_fit_test.cpp
      floor_roll_test.cpp
      floor_removal_test.cpp
      ground_profile_test.cpp
      height_band_test.cpp
      obstacle_extraction_test.cpp
      occupancy_grid_test.cpp
      online_ground_test.cpp
      roll_compensation_test.cpp
      xh_map_test.cpp
      xh_stage_test.cpp
    LIBRARIES xhmap_xh)
  xhmap_add_gtest(NAME xhmap_xh_pictures_test
    SOURCES stage_pictures_test.cpp
    LIBRARIES xhmap_xh_pictures OpenCV::imgcodecs)
  # Real disparity from shared/data (skips when it is not there).
  xhmap_add_gtest(NAME xhmap_xh_sidewalk_test
    SOURCES sidewalk_test.cpp
    LIBRARIES xhmap_xh_pictures OpenCV::imgcodecs)
  xhmap_add_gtest(NAME xhmap_xh_calibrate_test
    SOURCES calibrate_main_test.cpp
    LIBRARIES xhmap_xh_options xhmap_disparity_io)
  target_compile_definitions(xhmap_xh_calibrate_test PRIVATE
    XHMAP_CALIBRATE_CLI="$<TARGET_FILE:xhmap-calibrate>")
  add_dependencies(xhmap_xh_calibrate_test xhmap-calibrate)
  xhmap_add_gtest(NAME xhmap_xh_options_test
    SOURCES xh_options_test.cpp
    LIBRARIES xhmap_xh_options xhmap_test_support)
  target_compile_definitions(xhmap_xh_options_test PRIVATE
    XHMAP_CONFIG_DIR="${XHMAP_CONFIG_DIR}")
  # Links the allocation counter (replaces the allocation functions).
  xhmap_add_gtest(NAME xhmap_xh_pipeline_test
    SOURCES pipeline_test.cpp
    LIBRARIES xhmap_xh xhmap_allocation_counter)
endif()
