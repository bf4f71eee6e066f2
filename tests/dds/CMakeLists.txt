# DDS-level tests: type names, and samples exchanged between processes over
# the localhost-only profile on a random domain per run.
xhmap_add_gtest(NAME xhmap_type_names_test SOURCES type_names_test.cpp LIBRARIES xhmap_msgs)

# Samples a hostile or broken peer sends, as bytes (tests and the hostile
# publisher).
xhmap_add_library(NAME xhmap_hostile_samples
  SOURCES hostile_samples.cpp
  PUBLIC xhmap_dds xhmap_msgs)

xhmap_add_gtest(NAME xhmap_checked_reader_test SOURCES checked_reader_test.cpp
                LIBRARIES xhmap_hostile_samples xhmap_allocation_counter LABELS dds)
xhmap_add_gtest(NAME xhmap_ros_graph_test SOURCES ros_graph_test.cpp LIBRARIES xhmap_dds
                LABELS dds)
xhmap_add_gtest(NAME xhmap_shared_memory_test SOURCES shared_memory_test.cpp
                LIBRARIES xhmap_dds LABELS dds)

# Sends hostile samples (bytes as they are) to a topic.
add_executable(xhmap_raw_publisher raw_publisher.cpp)
target_link_libraries(xhmap_raw_publisher PRIVATE xhmap_hostile_samples xhmap_command_line)
xhmap_target_warnings(xhmap_raw_publisher)

add_executable(xhmap_fastdds_peer fastdds_peer.cpp)
target_link_libraries(xhmap_fastdds_peer PRIVATE xhmap_dds xhmap_msgs xhmap_command_line)
target_include_directories(xhmap_fastdds_peer PRIVATE ${PROJECT_SOURCE_DIR})
xhmap_target_warnings(xhmap_fastdds_peer)

# Two Fast DDS processes exchange the samples of tests/interop/interop_pattern.h
# through the localhost-only profile; the runner picks a random domain per run.
set(fastdds_peer $<TARGET_FILE:xhmap_fastdds_peer>)
set(fastdds_env --env FASTRTPS_DEFAULT_PROFILES_FILE=${XHMAP_QOS_PROFILES_FILE}
    --env ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)
function(xhmap_dds_pair_test)
  cmake_parse_arguments(ARG "" "NAME" "ARGS" ${ARGN})
  xhmap_add_peer_pair_test(NAME ${ARG_NAME} LABEL dds ${ARG_UNPARSED_ARGUMENTS}
                           ARGS ${fastdds_env} ${ARG_ARGS})
endfunction()

# A 640x480 32FC1 disparity with the sensor_data profile (best effort):
# the reader is up first and must see 3 intact frames.
xhmap_dds_pair_test(NAME dds_disparity_sensor_data SAMPLE disparity
  WRITER ${fastdds_peer} WRITER_OPTIONS "--timeout 30"
  READER ${fastdds_peer} READER_OPTIONS "--timeout 30")

# The map profile: the reader joins after the writer's last write and still
# gets the grid (transient local).
xhmap_dds_pair_test(NAME dds_grid_map_late_joiner SAMPLE grid
  WRITER ${fastdds_peer} WRITER_OPTIONS "--count 5 --linger 8"
  READER ${fastdds_peer} READER_OPTIONS "--timeout 20")

# The field checks can fail: spoiled samples are rejected by name.
xhmap_dds_pair_test(NAME dds_grid_rejects_bad_cell SAMPLE grid
  WRITER ${fastdds_peer} WRITER_OPTIONS "--linger 8"
  READER ${fastdds_peer} READER_OPTIONS "--timeout 20" CORRUPT data MISMATCH "data\\[[0-9]+\\]")
xhmap_dds_pair_test(NAME dds_disparity_rejects_bad_focal SAMPLE disparity
  WRITER ${fastdds_peer} WRITER_OPTIONS "--timeout 30"
  READER ${fastdds_peer} READER_OPTIONS "--timeout 30" CORRUPT f MISMATCH "f: ")

# Discovery as ROS_AUTOMATIC_DISCOVERY_RANGE, ROS_STATIC_PEERS and the
# localhost profile's participant range make it, between processes
# (discovery_test.py says what each case asserts).
add_executable(xhmap_discovery_peer discovery_peer.cpp)
target_link_libraries(xhmap_discovery_peer PRIVATE xhmap_service xhmap_dds xhmap_msgs xhmap_text
                                                   xhmap_command_line)
target_include_directories(xhmap_discovery_peer PRIVATE ${PROJECT_SOURCE_DIR})
xhmap_target_warnings(xhmap_discovery_peer)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(case crowd crowd_range_4 off static_peers)
  add_test(NAME dds_discovery_${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/discovery_test.py
            --peer $<TARGET_FILE:xhmap_discovery_peer> --profiles ${XHMAP_QOS_PROFILES_FILE}
            --test-profiles ${CMAKE_CURRENT_SOURCE_DIR}/discovery_profiles.xml ${case})
  # Ten processes at once: alone, so that 2 cores are not shared with more.
  set_tests_properties(dds_discovery_${case} PROPERTIES LABELS dds TIMEOUT 150 RUN_SERIAL TRUE
    ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endforeach()

# DDS Security between processes (security_test.py says what each case
# asserts): keys made by scripts/security.sh at test time, the loopback only.
foreach(case flow refusals)
  add_test(NAME dds_security_${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/security_test.py
            --bin ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR}
            --profiles ${XHMAP_QOS_PROFILES_FILE} ${case})
  set_tests_properties(dds_security_${case} PROPERTIES LABELS dds TIMEOUT 120 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77 ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endforeach()
