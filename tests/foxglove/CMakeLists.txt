# xhmap-foxglove with the running services, its clients npm's Foxglove
# packages and headless Chromium (run_foxglove.py; the npm packages are
# tests/record's).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(scenario client hostile browser arguments)
  add_test(NAME foxglove_${scenario}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_foxglove.py
            --bin ${PROJECT_BINARY_DIR} --config ${PROJECT_SOURCE_DIR}/tests/services
            --profiles ${XHMAP_QOS_PROFILES_FILE} --scenario ${scenario}
            --artifacts ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(foxglove_${scenario} PROPERTIES LABELS dds TIMEOUT 180
    ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endforeach()
set_tests_properties(foxglove_client foxglove_hostile foxglove_browser PROPERTIES RUN_SERIAL TRUE)
