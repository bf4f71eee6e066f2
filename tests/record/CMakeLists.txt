# xhmap-record against the running services, read back by an independent
# MCAP reader (read_mcap.mjs and its npm packages, see package.json), and
# the camera's and tilt service's replay of a recording.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(scenario services arguments detect replay bad_recordings)
  add_test(NAME record_${scenario}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_record.py
            --bin ${PROJECT_BINARY_DIR} --config ${PROJECT_SOURCE_DIR}/tests/services
            --profiles ${XHMAP_QOS_PROFILES_FILE} --scenario ${scenario})
  set_tests_properties(record_${scenario} PROPERTIES LABELS dds TIMEOUT 120
    ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endforeach()
set_tests_properties(record_services record_detect PROPERTIES RUN_SERIAL TRUE)

set_tests_properties(record_replay PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)

# Prints a recording's grids, frames and IMU samples for the replay scenario.
add_executable(xhmap_test_mcap_messages mcap_messages.cpp)
target_include_directories(xhmap_test_mcap_messages PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_test_mcap_messages PRIVATE xhmap_mcap xhmap_dds xhmap_msgs)
xhmap_target_warnings(xhmap_test_mcap_messages)
