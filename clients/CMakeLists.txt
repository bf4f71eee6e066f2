add_subdirectory(grid_viewer)
add_subdirectory(grid_demo)
add_subdirectory(python)
add_subdirectory(record)
