add_subdirectory(dds)
add_subdirectory(interop)
add_subdirectory(config)
add_subdirectory(services)
add_subdirectory(programs)
add_subdirectory(scene)
add_subdirectory(docker)
add_subdirectory(support)
add_subdirectory(tooling)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME idl_ros2_msg_files_match
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/idl/msg_matches_idl.py ${PROJECT_SOURCE_DIR})
set_tests_properties(idl_ros2_msg_files_match PROPERTIES LABELS unit)
