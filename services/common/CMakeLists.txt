# Headers are included by their path from the project root,
# e.g. "services/common/geometry/stereo_camera.h".
add_library(xhmap_geometry INTERFACE)
target_include_directories(xhmap_geometry INTERFACE ${PROJECT_SOURCE_DIR})

add_subdirectory(config)
add_subdirectory(dds)
add_subdirectory(disparity_io)
add_subdirectory(program)
add_subdirectory(service)
add_subdirectory(text)

if(BUILD_TESTING)
  add_subdirectory(testing)
endif()
