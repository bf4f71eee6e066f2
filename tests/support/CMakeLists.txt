# Unit tests (labels unit and python) of xhmap_testing, the Python test-support
# package the service, interop, docker and listener tests share. The probe
# test runs the real xhmap_service_probe, on the localhost profile.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(support_test_env ${XHMAP_PYTHON_TEST_ENV}
    ROS_LOCALHOST_ONLY=1
    FASTRTPS_DEFAULT_PROFILES_FILE=${XHMAP_QOS_PROFILES_FILE}
    XHMAP_SERVICE_PROBE=$<TARGET_FILE:xhmap_service_probe>)
# Only the probe test runs compiled code: the sanitized tree runs it alone.
set(support_tests probe)
if(NOT XHMAP_SANITIZE)
  list(APPEND support_tests process domains scene nav2 outcome arguments grid_records)
endif()
foreach(name ${support_tests})
  add_test(NAME python_testing_${name}
    COMMAND ${Python3_EXECUTABLE} -B -m unittest -v test_${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_testing_${name} PROPERTIES
    LABELS "unit;python" TIMEOUT 120 ENVIRONMENT "${support_test_env}")
endforeach()
