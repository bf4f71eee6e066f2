# XH-map stage and whole obstacle pipeline against OpenCV calcHist and memcpy.
add_executable(xhmap_xh_benchmark xh_benchmark.cpp)
target_link_libraries(xhmap_xh_benchmark PRIVATE
  xhmap_xh xhmap_scene OpenCV::imgproc benchmark::benchmark)
xhmap_target_warnings(xhmap_xh_benchmark)

# The floor's residual roll, alone and in the pipeline.
add_executable(xhmap_floor_roll_benchmark floor_roll_benchmark.cpp)
target_link_libraries(xhmap_floor_roll_benchmark PRIVATE
  xhmap_xh xhmap_scene_testing benchmark::benchmark)
xhmap_target_warnings(xhmap_floor_roll_benchmark)

# The pipeline on real disparity files (KITTI frames matched by
# xhmap-match), with a preset's options: benchmarks/run_all.sh runs it.
add_executable(xhmap_real_frame_benchmark real_frame_benchmark.cpp)
target_link_libraries(xhmap_real_frame_benchmark PRIVATE
  xhmap_xh_options xhmap_evaluation_options xhmap_disparity_io benchmark::benchmark)
xhmap_target_warnings(xhmap_real_frame_benchmark)
