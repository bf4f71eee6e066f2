# Python listeners for the xhmap topics, without ROS: libxhmap_listener.so, a
# small C ABI over the project's DDS layer (native/), loaded by the ctypes
# package xhmap_listener. The package is staged into this build folder next
# to the library, which is where it looks for it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Received DDS messages to the flat structs of the C API.
xhmap_add_library(NAME xhmap_listener_conversions
  SOURCES native/listener_conversions.cpp
  PUBLIC xhmap_msgs)
set_target_properties(xhmap_listener_conversions PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(xhmap_listener SHARED native/xhmap_listener.cpp)
target_include_directories(xhmap_listener PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_listener PRIVATE xhmap_listener_conversions xhmap_dds xhmap_msgs)
set_target_properties(xhmap_listener PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Only the xhmap_listener_* functions are exported: the static libraries
# linked in (generated types, DDS layer) stay internal to the library.
set(listener_exports ${CMAKE_CURRENT_SOURCE_DIR}/native/xhmap_listener.map)
target_link_options(xhmap_listener PRIVATE -Wl,--version-script=${listener_exports}
                    -Wl,--no-undefined)
set_property(TARGET xhmap_listener APPEND PROPERTY LINK_DEPENDS ${listener_exports})
xhmap_target_warnings(xhmap_listener)

# The package, and the QoS profiles it loads by default, staged beside the
# library: BUILD/clients/python/{libxhmap_listener.so,xhmap_listener/}.
set(xhmap_listener_py_files __init__.py __main__.py _native.py cli.py listener.py messages.py)
set(staged_dir ${CMAKE_CURRENT_BINARY_DIR}/xhmap_listener)
set(staged_files)
foreach(file ${xhmap_listener_py_files})
  add_custom_command(
    OUTPUT ${staged_dir}/${file}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${staged_dir}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/xhmap_listener/${file}
            ${staged_dir}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/xhmap_listener/${file}
    COMMENT "Staging xhmap_listener/${file}")
  list(APPEND staged_files ${staged_dir}/${file})
endforeach()
add_custom_command(
  OUTPUT ${staged_dir}/xhmap_profiles.xml
  COMMAND ${CMAKE_COMMAND} -E make_directory ${staged_dir}
  COMMAND ${CMAKE_COMMAND} -E copy ${XHMAP_QOS_PROFILES_FILE} ${staged_dir}/xhmap_profiles.xml
  DEPENDS ${XHMAP_QOS_PROFILES_FILE}
  COMMENT "Staging xhmap_listener/xhmap_profiles.xml")
list(APPEND staged_files ${staged_dir}/xhmap_profiles.xml)
add_custom_target(xhmap_listener_python ALL DEPENDS ${staged_files} xhmap_listener)

# The C API used from C, as the header documents it.
add_executable(xhmap-listener-c-example examples/c_grid_listener.c)
target_link_libraries(xhmap-listener-c-example PRIVATE xhmap_listener xhmap_project_includes)
set_target_properties(xhmap-listener-c-example PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(xhmap-listener-c-example PRIVATE -Wpedantic)
xhmap_target_warnings(xhmap-listener-c-example)

# Install: the library inside the package folder (where the package looks),
# the header for C users.
set(XHMAP_LISTENER_PYTHON_DIR "lib/python3/dist-packages"
    CACHE STRING "Install folder of the xhmap_listener package, relative to the prefix")
install(TARGETS xhmap_listener
        LIBRARY DESTINATION ${XHMAP_LISTENER_PYTHON_DIR}/xhmap_listener
        COMPONENT xhmap_listener)
foreach(file ${xhmap_listener_py_files})
  install(FILES xhmap_listener/${file} DESTINATION ${XHMAP_LISTENER_PYTHON_DIR}/xhmap_listener
          COMPONENT xhmap_listener)
endforeach()
install(FILES ${XHMAP_QOS_PROFILES_FILE} DESTINATION ${XHMAP_LISTENER_PYTHON_DIR}/xhmap_listener
        COMPONENT xhmap_listener)
install(FILES native/xhmap_listener.h DESTINATION include/xhmap COMPONENT xhmap_listener)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_listener_conversions_test
                  SOURCES native/listener_conversions_test.cpp
                  LIBRARIES xhmap_listener_conversions)

  # Python tests (unittest, standard library only) against the staged
  # package. The publishers are the project's own programs; every one runs
  # on a random domain with ROS_LOCALHOST_ONLY=1 and the localhost profile.
  # The staged package and the shared test code (xhmap_testing) are on the path.
  set(python_test_env
    PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}:${XHMAP_PYTHON_TEST_SUPPORT_DIR}
    PYTHONDONTWRITEBYTECODE=1
    ROS_LOCALHOST_ONLY=1
    XHMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    XHMAP_BUILD_DIR=${PROJECT_BINARY_DIR}
    XHMAP_QOS_PROFILES_FILE=${XHMAP_QOS_PROFILES_FILE}
    XHMAP_GRID_DEMO=$<TARGET_FILE:xhmap-grid-demo>
    XHMAP_FASTDDS_PEER=$<TARGET_FILE:xhmap_fastdds_peer>
    XHMAP_RAW_PUBLISHER=$<TARGET_FILE:xhmap_raw_publisher>)
  foreach(name messages library_path grid_demo grid_peer hostile services)
    add_test(NAME python_listener_${name}
      COMMAND ${Python3_EXECUTABLE} -B -m unittest -v test_${name}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_listener_${name} PROPERTIES
      LABELS python TIMEOUT 120 ENVIRONMENT "${python_test_env}")
  endforeach()
  # Starts the three services, as the dds-labelled service tests do.
  set_tests_properties(python_listener_services PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
endif()
