add_subdirectory(scene)
add_subdirectory(stereo)

include(GNUInstallDirs)

# The camera service: the stereo core behind a DDS node.
xhmap_add_library(NAME xhmap_camera_service_options
  SOURCES camera_service_options.cpp
  PUBLIC xhmap_stereo xhmap_config xhmap_geometry
  PRIVATE xhmap_scene_options)

xhmap_add_library(NAME xhmap_camera_conversions
  SOURCES camera_conversions.cpp
  PUBLIC xhmap_stereo xhmap_camera_service_options xhmap_geometry xhmap_service xhmap_msgs)


# The media module: the file and device sources (xhmap_stereo_media, with
# OpenCV's imgcodecs and videoio and everything they pull in) as a shared
# object that xhmap-camera loads only when its configuration selects image
# files, video devices or disparity replay. It sits next to the executable in
# the build tree and in lib/xhmap/ once installed. The static libraries'
# symbols stay inside it. Measured on Debian bookworm: the demo scene runs at
# about 55 MB resident; a file, video or replay source, with the module and
# OpenCV's codec stack loaded, at about 95 to 118 MB.
add_library(xhmap_camera_media MODULE media_module_entry.cpp)
target_include_directories(xhmap_camera_media PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_camera_media PRIVATE xhmap_stereo_media)
target_link_options(xhmap_camera_media PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
set_target_properties(xhmap_camera_media PROPERTIES
  PREFIX ""
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
xhmap_target_warnings(xhmap_camera_media)

# Finds and loads the media module (dlopen).
set(XHMAP_CAMERA_MEDIA_MODULE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/xhmap)
file(RELATIVE_PATH XHMAP_CAMERA_MEDIA_MODULE_INSTALL_DIR
     ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/xhmap)
xhmap_add_library(NAME xhmap_camera_media_loader
  SOURCES media_module.cpp
  PUBLIC xhmap_stereo_media_options
  PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(xhmap_camera_media_loader PRIVATE
  XHMAP_CAMERA_MEDIA_MODULE_NAME="$<TARGET_FILE_NAME:xhmap_camera_media>"
  XHMAP_CAMERA_MEDIA_MODULE_INSTALL_DIR="${XHMAP_CAMERA_MEDIA_MODULE_INSTALL_DIR}")

add_executable(xhmap-camera camera_main.cpp camera_node.cpp)
target_link_libraries(xhmap-camera PRIVATE xhmap_camera_conversions xhmap_camera_options
                                           xhmap_camera_service_options xhmap_camera_media_loader
                                           xhmap_service)
set_target_properties(xhmap-camera PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Building the camera builds the module it loads.
add_dependencies(xhmap-camera xhmap_camera_media)
xhmap_target_warnings(xhmap-camera)

install(TARGETS xhmap-camera RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT xhmap_camera)
install(TARGETS xhmap_camera_media LIBRARY DESTINATION ${XHMAP_CAMERA_MEDIA_MODULE_DESTINATION}
        COMPONENT xhmap_camera)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_camera_conversions_test
                  SOURCES camera_conversions_test.cpp camera_service_options_test.cpp
                  LIBRARIES xhmap_camera_conversions xhmap_camera_options xhmap_test_support)

  # Built in this folder, next to the module, which it finds as xhmap-camera
  # does. It links no source code: every source it opens comes from the module.
  xhmap_add_gtest(NAME xhmap_camera_media_module_test SOURCES media_module_test.cpp
                  LIBRARIES xhmap_camera_media_loader xhmap_disparity_io Eigen3::Eigen OpenCV::imgcodecs
                            xhmap_test_support ${CMAKE_DL_LIBS})
  target_compile_definitions(xhmap_camera_media_module_test PRIVATE
    XHMAP_CAMERA_MEDIA_MODULE="$<TARGET_FILE:xhmap_camera_media>")
  add_dependencies(xhmap_camera_media_module_test xhmap_camera_media)

  # Runs xhmap-camera (DDS on this machine only).
  xhmap_add_gtest(NAME xhmap_camera_main_test SOURCES camera_main_test.cpp
                  LIBRARIES xhmap_project_includes Eigen3::Eigen OpenCV::core OpenCV::imgcodecs
                            xhmap_test_support
                  LABELS dds)
  target_compile_definitions(xhmap_camera_main_test PRIVATE
    XHMAP_CAMERA_CLI="$<TARGET_FILE:xhmap-camera>"
    XHMAP_CAMERA_MEDIA_MODULE="$<TARGET_FILE:xhmap_camera_media>"
    XHMAP_CONFIG_DIR="${XHMAP_CONFIG_DIR}"
    XHMAP_QOS_PROFILES_FILE="${XHMAP_QOS_PROFILES_FILE}")
  add_dependencies(xhmap_camera_main_test xhmap-camera xhmap_camera_media)
endif()
