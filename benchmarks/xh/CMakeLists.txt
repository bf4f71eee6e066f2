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
