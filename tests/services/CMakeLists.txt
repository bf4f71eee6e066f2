# Multi-process tests of the three services (label dds): run_services.py
# starts them as separate processes on a random domain over the
# localhost-only profile and watches them with xhmap_service_probe; its
# scenarios are in scenarios/, the shared test code in tests/support.
add_executable(xhmap_service_probe service_probe.cpp)
target_link_libraries(xhmap_service_probe PRIVATE xhmap_grid xhmap_dds xhmap_msgs xhmap_command_line)
xhmap_target_warnings(xhmap_service_probe)

# The frames a late joiner sees: rt/tf_static and the Imu's frame id.
add_executable(xhmap_frames_probe frames_probe.cpp)
target_link_libraries(xhmap_frames_probe PRIVATE xhmap_dds xhmap_msgs xhmap_command_line)
xhmap_target_warnings(xhmap_frames_probe)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(sanitized_flag "")
if(XHMAP_SANITIZE)
  set(sanitized_flag --sanitized)
endif()
foreach(scenario frames grid tilt tilt_kill tilt_kill_rolled restart cyclone cyclone_rate hostile
                 hostile_bytes calibrate paper)
  add_test(NAME services_${scenario}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_services.py
            --bin ${PROJECT_BINARY_DIR} --config ${CMAKE_CURRENT_SOURCE_DIR}
            --profiles ${XHMAP_QOS_PROFILES_FILE}
            --cyclone-config ${PROJECT_SOURCE_DIR}/tests/interop/cyclonedds_localhost.xml
            --scenario ${scenario} ${sanitized_flag})
  set_tests_properties(services_${scenario} PROPERTIES LABELS dds TIMEOUT 150 RUN_SERIAL TRUE
    ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endforeach()

# Ten SIGKILLs and restarts of the services, then the killed participants'
# 20 s lease: about 2 minutes.
add_test(NAME services_kill_cycle
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_services.py
          --bin ${PROJECT_BINARY_DIR} --config ${CMAKE_CURRENT_SOURCE_DIR}
          --profiles ${XHMAP_QOS_PROFILES_FILE} --scenario kill_cycle ${sanitized_flag})
set_tests_properties(services_kill_cycle PROPERTIES LABELS dds TIMEOUT 180 RUN_SERIAL TRUE
  ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
