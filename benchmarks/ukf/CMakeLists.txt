# UKF predict + update and the tracker, with baselines from the same run.
add_executable(xhmap_ukf_benchmark ukf_benchmark.cpp)
target_link_libraries(xhmap_ukf_benchmark PRIVATE xhmap_tracking benchmark::benchmark)
xhmap_target_warnings(xhmap_ukf_benchmark)
