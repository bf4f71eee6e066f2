# DDS-level tests: type names, and samples exchanged between processes over
# the localhost-only profile on a random domain per run.
xhmap_add_gtest(NAME xhmap_type_names_test SOURCES type_names_test.cpp LIBRARIES xhmap_msgs)

# Samples a hostile or broken peer sends, as bytes (tests and the hostile
# publisher).
add_library(xhmap_hostile_samples STATIC hostile_samples.cpp)
target_link_libraries(xhmap_hostile_samples PUBLIC xhmap_dds xhmap_msgs)
target_include_directories(xhmap_hostile_samples PUBLIC ${PROJECT_SOURCE_DIR})
xhmap_target_warnings(xhmap_hostile_samples)

xhmap_add_gtest(NAME xhmap_checked_reader_test SOURCES checked_reader_test.cpp
                LIBRARIES xhmap_hostile_samples xhmap_allocation_counter LABELS dds)
xhmap_add_gtest(NAME xhmap_ros_graph_test SOURCES ros_graph_test.cpp LIBRARIES xhmap_dds
                LABELS dds)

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
set(fastdds_env --env FASTRTPS_DEFAULT_PROFILES_FILE=${XHMAP_QOS_PROFILES_FILE})
function(xhmap_dds_pair_test)
  cmake_parse_arguments(ARG "" "NAME" "ARGS" ${ARGN})
  xhmap_add_peer_pair_test(NAME ${ARG_NAME} LABEL dds ARGS ${fastdds_env} ${ARG_ARGS})
endfunction()

# A 640x480 32FC1 disparity with the sensor_data profile (best effort):
# the reader is up first and must see 3 intact frames.
xhmap_dds_pair_test(NAME dds_disparity_sensor_data ARGS
  --a "${fastdds_peer} recv-disparity --domain {domain} --topic rt/stereo/disparity --timeout 30 --count 3"
  --b "${fastdds_peer} send-disparity --domain {domain} --topic rt/stereo/disparity --timeout 30"
  --b-after "^READY "
  --a-match "^OK DisparityImage 640x480 32FC1 ")

# The map profile: the reader joins after the writer's last write and still
# gets the grid (transient local).
xhmap_dds_pair_test(NAME dds_grid_map_late_joiner ARGS
  --a "${fastdds_peer} send-grid --domain {domain} --topic rt/obstacles/grid --count 5 --linger 8"
  --b "${fastdds_peer} recv-grid --domain {domain} --topic rt/obstacles/grid --timeout 20"
  --b-after "^WROTE " --b-delay 1.0
  --b-match "^OK OccupancyGrid 37x23 ")

# The field checks can fail: spoiled samples are rejected by name.
xhmap_dds_pair_test(NAME dds_grid_rejects_bad_cell ARGS
  --a "${fastdds_peer} send-grid --domain {domain} --topic rt/obstacles/grid --corrupt data --linger 8"
  --b "${fastdds_peer} recv-grid --domain {domain} --topic rt/obstacles/grid --timeout 20"
  --b-after "^WROTE " --b-expect 1
  --b-match "^MISMATCH OccupancyGrid data\\[")
xhmap_dds_pair_test(NAME dds_disparity_rejects_bad_focal ARGS
  --a "${fastdds_peer} recv-disparity --domain {domain} --topic rt/stereo/disparity --timeout 30"
  --b "${fastdds_peer} send-disparity --domain {domain} --topic rt/stereo/disparity --timeout 30 --corrupt f"
  --b-after "^READY " --a-expect 1
  --a-match "^MISMATCH DisparityImage f: ")
