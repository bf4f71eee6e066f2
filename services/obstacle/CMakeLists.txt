add_subdirectory(xh)
add_subdirectory(ukf)
add_subdirectory(tracking)
