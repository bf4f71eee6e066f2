# xhmap-record against the running services, read back by an independent
# MCAP reader (read_mcap.mjs and its npm packages, see package.json).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(scenario services arguments detect)
  add_test(NAME record_${scenario}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_record.py
            --bin ${PROJECT_BINARY_DIR} --config ${PROJECT_SOURCE_DIR}/tests/services
            --profiles ${XHMAP_QOS_PROFILES_FILE} --scenario ${scenario})
  set_tests_properties(record_${scenario} PROPERTIES LABELS dds TIMEOUT 120
    ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endforeach()
set_tests_properties(record_services record_detect PROPERTIES RUN_SERIAL TRUE)

