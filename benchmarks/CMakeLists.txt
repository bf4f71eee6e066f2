# Google Benchmark programs. Each prints its figures and the ratios against a
# baseline measured in the same run.
add_subdirectory(xh)
add_subdirectory(ukf)

add_subdirectory(services)
