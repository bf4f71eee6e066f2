# Tests across services on synthetic scenes: frames rendered by the camera's
# scene library (exact disparity, labels and ground truth) through the
# obstacle service's XH-map pipeline.
xhmap_add_gtest(NAME xhmap_xh_scene_test
  SOURCES xh_scene_test.cpp
  LIBRARIES xhmap_xh_pictures xhmap_scene_testing
  TIMEOUT 300)

# The tracker on 60 s of the demo scene with the shipped configuration.
xhmap_add_gtest(NAME xhmap_tracking_scene_test
  SOURCES tracking_scene_test.cpp
  LIBRARIES xhmap_obstacle_frame xhmap_obstacle_options xhmap_scene_options xhmap_camera_options
  TIMEOUT 900)
target_compile_definitions(xhmap_tracking_scene_test PRIVATE
  XHMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# config/paper/ on 3 s of the demo scene.
xhmap_add_gtest(NAME xhmap_paper_preset_test
  SOURCES paper_preset_test.cpp
  LIBRARIES xhmap_obstacle_frame xhmap_obstacle_options xhmap_scene_options xhmap_pictures)
target_compile_definitions(xhmap_paper_preset_test PRIVATE
  XHMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Ramps, steps, drop-offs and noisy disparity through the shipped pipeline
# configuration, calibrated against profile floor modes.
xhmap_add_gtest(NAME xhmap_ground_scene_test
  SOURCES ground_scene_test.cpp
  LIBRARIES xhmap_xh_options xhmap_scene_testing
  TIMEOUT 300)
target_compile_definitions(xhmap_ground_scene_test PRIVATE
  XHMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The floor's residual roll on rendered scenes, and the pipeline on frames
# of an oscillating roll paired with a late IMU roll.
xhmap_add_gtest(NAME xhmap_roll_lag_scene_test
  SOURCES roll_lag_scene_test.cpp
  LIBRARIES xhmap_xh xhmap_scene_testing
  TIMEOUT 300)
