add_subdirectory(common)
add_subdirectory(camera)
add_subdirectory(tilt)
add_subdirectory(obstacle)
