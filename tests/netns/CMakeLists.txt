# Two "hosts" in network namespaces the test makes (label netns, as root):
# grids cross a veth pair over the shipped default and the udp profile and
# through a Fast DDS discovery server, and do not over the localhost profile. Skipped (77)
# where namespaces cannot be made.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(case default udp discovery_server localhost)
  add_test(NAME netns_${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.py
            --bin ${PROJECT_BINARY_DIR} --config ${PROJECT_SOURCE_DIR}/tests/services
            --profiles ${XHMAP_QOS_PROFILES_FILE} ${case})
  set_tests_properties(netns_${case} PROPERTIES LABELS netns TIMEOUT 150 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77 ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endforeach()
