# Headers are included by their path from the project root, e.g.
# "services/common/geometry/stereo_camera.h": every library states the root
# as its own include folder. Programs and tests that link no project library
# but include project headers (C peers, header-only checks) link this.
add_library(xhmap_project_includes INTERFACE)
target_include_directories(xhmap_project_includes INTERFACE ${PROJECT_SOURCE_DIR})

add_subdirectory(config)
add_subdirectory(dds)
add_subdirectory(disparity_io)
add_subdirectory(geometry)
add_subdirectory(grid)
add_subdirectory(grid_messages)
add_subdirectory(health)
add_subdirectory(mcap)
add_subdirectory(pictures)
add_subdirectory(program)
add_subdirectory(service)
add_subdirectory(text)

if(BUILD_TESTING)
  add_subdirectory(testing)
endif()
