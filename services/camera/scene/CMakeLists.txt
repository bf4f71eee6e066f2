# Synthetic stereo scenes with ground truth: ray-cast disparity, labels and
# textured left/right images of a floor with boxes and cylinders.
xhmap_add_library(NAME xhmap_scene
  SOURCES floor.cpp random.cpp ray_cast.cpp scene.cpp texture.cpp
  PUBLIC xhmap_geometry OpenCV::core Eigen3::Eigen)

# Scene files (YAML) into SceneOptions.
xhmap_add_library(NAME xhmap_scene_options
  SOURCES scene_options.cpp
  PUBLIC xhmap_scene xhmap_config)

# Renders a scene file to disparity, label and image files.
add_executable(xhmap-scene scene_main.cpp)
target_link_libraries(xhmap-scene PRIVATE xhmap_scene_options xhmap_disparity_io xhmap_program
                                          xhmap_command_line
                                          OpenCV::imgcodecs)
xhmap_target_warnings(xhmap-scene)

if(BUILD_TESTING OR XHMAP_BUILD_BENCHMARKS)
  # Scenes and frame accessors the scene tests share (also those of other
  # services, in tests/, and the stereo benchmark's scene).
  add_library(xhmap_scene_testing STATIC scene_testing.cpp)
  target_link_libraries(xhmap_scene_testing PUBLIC xhmap_scene)
  xhmap_target_warnings(xhmap_scene_testing)
endif()

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_scene_test
    SOURCES floor_test.cpp random_test.cpp ray_cast_test.cpp scene_test.cpp texture_test.cpp
    LIBRARIES xhmap_scene xhmap_scene_testing OpenCV::calib3d OpenCV::imgproc)
  xhmap_add_gtest(NAME xhmap_scene_options_test
    SOURCES scene_options_test.cpp
    LIBRARIES xhmap_scene_options xhmap_test_support)
  target_compile_definitions(xhmap_scene_options_test PRIVATE
    XHMAP_SCENES_DIR="${XHMAP_CONFIG_DIR}/scenes")
  xhmap_add_gtest(NAME xhmap_scene_main_test
    SOURCES scene_main_test.cpp
    LIBRARIES xhmap_scene_options xhmap_disparity_io OpenCV::imgcodecs xhmap_test_support)
  target_compile_definitions(xhmap_scene_main_test PRIVATE
    XHMAP_SCENE_CLI="$<TARGET_FILE:xhmap-scene>"
    XHMAP_SCENES_DIR="${XHMAP_CONFIG_DIR}/scenes")
  add_dependencies(xhmap_scene_main_test xhmap-scene)
endif()

if(XHMAP_BUILD_BENCHMARKS)
  add_executable(xhmap_scene_benchmark scene_benchmark.cpp)
  target_link_libraries(xhmap_scene_benchmark PRIVATE xhmap_scene benchmark::benchmark)
  xhmap_target_warnings(xhmap_scene_benchmark)
endif()
