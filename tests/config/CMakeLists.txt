xhmap_add_gtest(NAME xhmap_config_files_test SOURCES config_files_test.cpp
                LIBRARIES xhmap_scene_options xhmap_camera_options xhmap_camera_service_options
                          xhmap_tilt_options xhmap_obstacle_options xhmap_xh_options
                          xhmap_evaluation_options xhmap_service
                          xhmap_test_support)
target_compile_definitions(xhmap_config_files_test PRIVATE XHMAP_CONFIG_DIR="${XHMAP_CONFIG_DIR}")
