# Scoring the obstacle grid against LiDAR ground truth: road plane fit,
# reference obstacle cells, precision and recall per range bin, overlay
# picture. Pure library: OpenCV, Eigen and plain data only.
xhmap_add_library(NAME xhmap_evaluation
  SOURCES frame_evaluation.cpp grid_score.cpp overlay_picture.cpp road_plane.cpp
  PUBLIC xhmap_xh xhmap_grid xhmap_geometry Eigen3::Eigen OpenCV::core
  PRIVATE OpenCV::imgproc)

xhmap_add_library(NAME xhmap_evaluation_options
  SOURCES evaluation_options.cpp
  PUBLIC xhmap_evaluation xhmap_config)

# xhmap-evaluate: matched and LiDAR disparity files -> scores and pictures.
add_executable(xhmap-evaluate evaluate_main.cpp)
target_link_libraries(xhmap-evaluate PRIVATE
  xhmap_evaluation_options xhmap_xh_options xhmap_disparity_io xhmap_program xhmap_command_line
  OpenCV::imgcodecs)
xhmap_target_warnings(xhmap-evaluate)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_evaluation_test SOURCES evaluation_test.cpp frame_evaluation_test.cpp
                  LIBRARIES xhmap_evaluation_options)
endif()
