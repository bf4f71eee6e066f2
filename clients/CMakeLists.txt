add_subdirectory(grid_viewer)
add_subdirectory(grid_demo)
