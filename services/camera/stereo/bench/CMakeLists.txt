# StereoBM / StereoSGBM throughput on a 640x480 scene pair, with the pair's
# copy and rectification measured in the same run as baselines.
add_executable(xhmap_stereo_benchmark stereo_benchmark.cpp)
target_link_libraries(xhmap_stereo_benchmark PRIVATE xhmap_stereo xhmap_scene_testing
                                                    benchmark::benchmark)
xhmap_target_warnings(xhmap_stereo_benchmark)
