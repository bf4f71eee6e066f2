# Interop with other DDS vendors: a Cyclone DDS peer that writes and checks
# the ROS 2 typed samples of interop_pattern.h, and ctest pairs of peers run
# by run_peer_pair.py with all traffic on the loopback interface.
find_package(CycloneDDS 0.10 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(CycloneIdl)

if(NOT XHMAP_IDL_FILES OR NOT XHMAP_IDL_ROOT)
  message(FATAL_ERROR "tests/interop needs XHMAP_IDL_FILES and XHMAP_IDL_ROOT from idl/")
endif()

# The project's IDL compiled for Cyclone's C API (generated code: no warning flags).
xhmap_cyclone_idlc(cyclone_msg_sources cyclone_msg_dir
  IDL_ROOT ${XHMAP_IDL_ROOT} IDL_FILES ${XHMAP_IDL_FILES})
add_library(xhmap_cyclone_msgs STATIC ${cyclone_msg_sources})
target_include_directories(xhmap_cyclone_msgs SYSTEM PUBLIC ${cyclone_msg_dir})
target_link_libraries(xhmap_cyclone_msgs PUBLIC CycloneDDS::ddsc)
set_target_properties(xhmap_cyclone_msgs PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

add_executable(xhmap_cyclone_peer
  cyclone_peer.c cyclone_peer_args.c cyclone_peer_disparity.c cyclone_peer_graph.c
  cyclone_peer_grid.c cyclone_peer.h interop_pattern.h)
target_link_libraries(xhmap_cyclone_peer PRIVATE xhmap_cyclone_msgs xhmap_project_includes)
set_target_properties(xhmap_cyclone_peer PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
xhmap_target_warnings(xhmap_cyclone_peer)

# The contract itself, pinned to literal values (and compiled as C++).
xhmap_add_gtest(NAME interop_pattern_test SOURCES interop_pattern_test.cpp
  LIBRARIES xhmap_project_includes LABELS unit)

# xhmap_interop_test(NAME name [ARGS ...] [SAMPLE ... (an exchange)])
# One ctest entry running run_peer_pair.py on the localhost-only Cyclone
# configuration (see xhmap_add_peer_pair_test); the runner picks a fresh
# random domain id for every run.
set(XHMAP_CYCLONE_LOCALHOST_XML ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_localhost.xml)
function(xhmap_interop_test)
  cmake_parse_arguments(ARG "" "NAME" "ARGS" ${ARGN})
  xhmap_add_peer_pair_test(NAME ${ARG_NAME} LABEL interop ${ARG_UNPARSED_ARGUMENTS}
                           ARGS --cyclone-config ${XHMAP_CYCLONE_LOCALHOST_XML} ${ARG_ARGS})
endfunction()

set(peer $<TARGET_FILE:xhmap_cyclone_peer>)
set(grid_topic "--topic rt/obstacles/grid")
set(disparity_topic "--topic rt/stereo/disparity")

# The reader starts only after the grid has been written: it must get it
# from the writer's transient-local history.
xhmap_interop_test(NAME interop_cyclone_grid_late_joiner SAMPLE grid
  WRITER ${peer} WRITER_OPTIONS "--timeout 30" READER ${peer} READER_OPTIONS "--timeout 30")

# The reader is up first; the writer waits for the match, then streams.
xhmap_interop_test(NAME interop_cyclone_disparity SAMPLE disparity
  WRITER ${peer} WRITER_OPTIONS "--timeout 30" READER ${peer} READER_OPTIONS "--timeout 30")

# The writer is up first and must wait until a reader appears.
xhmap_interop_test(NAME interop_cyclone_disparity_writer_first ARGS
  --a "${peer} send-disparity --domain {domain} ${disparity_topic} --timeout 30"
  --b "${peer} recv-disparity --domain {domain} ${disparity_topic} --timeout 30"
  --b-delay 1.5
  --b-match "^OK DisparityImage 640x480 ")

# The checks can fail: a writer that corrupts one field is rejected, and the
# reader names that field.
xhmap_interop_test(NAME interop_cyclone_grid_rejects_bad_cell SAMPLE grid
  WRITER ${peer} WRITER_OPTIONS "--timeout 30" READER ${peer} READER_OPTIONS "--timeout 30"
  CORRUPT data MISMATCH "data\\[[0-9]+\\]")
xhmap_interop_test(NAME interop_cyclone_disparity_rejects_bad_pixel SAMPLE disparity
  WRITER ${peer} WRITER_OPTIONS "--timeout 30" READER ${peer} READER_OPTIONS "--timeout 30"
  CORRUPT image.data MISMATCH "image.data\\(u=")

# A reader with no writer times out with status 3; bad arguments give 2.
xhmap_interop_test(NAME interop_cyclone_recv_timeout ARGS
  --a "${peer} recv-grid --domain {domain} ${grid_topic} --timeout 1"
  --a-expect 3 --a-match "^TIMEOUT OccupancyGrid")
xhmap_interop_test(NAME interop_cyclone_bad_arguments ARGS
  --a "${peer} recv-grid --domain 999 ${grid_topic}"
  --a-expect 2)

# Cross-vendor: our Fast DDS side (tests/dds/fastdds_peer.cpp, localhost-only
# profile) against the Cyclone DDS peer, in both directions for both types.
set(fastdds_peer $<TARGET_FILE:xhmap_fastdds_peer>)
set(fastdds_env --env FASTRTPS_DEFAULT_PROFILES_FILE=${XHMAP_QOS_PROFILES_FILE}
    --env ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)

# Each way, a map-profile grid reaches a reader of the other vendor that
# joins after the last write, and a sensor_data DisparityImage stream arrives
# intact. The Fast DDS peer writes a fixed number of grids and lingers; the
# Cyclone peer writes once a reader matches.
set(fastdds_program ${fastdds_peer})
set(fastdds_grid_writer_options "--count 3 --linger 10")
set(cyclone_program ${peer})
set(cyclone_grid_writer_options "--timeout 30")
foreach(writer IN ITEMS fastdds cyclone)
  if(writer STREQUAL "fastdds")
    set(reader cyclone)
  else()
    set(reader fastdds)
  endif()
  xhmap_interop_test(NAME interop_${writer}_grid_to_${reader} ARGS ${fastdds_env} SAMPLE grid
    WRITER ${${writer}_program} WRITER_OPTIONS "${${writer}_grid_writer_options}"
    READER ${${reader}_program} READER_OPTIONS "--timeout 20")
  xhmap_interop_test(NAME interop_${writer}_disparity_to_${reader} ARGS ${fastdds_env}
    SAMPLE disparity WRITER ${${writer}_program} WRITER_OPTIONS "--timeout 30"
    READER ${${reader}_program} READER_OPTIONS "--timeout 30")
endforeach()

# A spoiled sample from our side is caught by the other vendor's checks.
xhmap_interop_test(NAME interop_fastdds_bad_pixel_rejected_by_cyclone ARGS ${fastdds_env}
  SAMPLE disparity WRITER ${fastdds_peer} WRITER_OPTIONS "--timeout 30"
  READER ${peer} READER_OPTIONS "--timeout 30" CORRUPT image.data MISMATCH "image.data\\(u=")

# The ROS 2 graph of a running service, read by Cyclone as a ROS 2 tool would:
# the node is announced on ros_discovery_info with exactly the reader and
# writer GUIDs Cyclone discovers for its participant, and the participant's
# USER_DATA names the enclave. The service runs until the peer is done.
set(service_config ${PROJECT_SOURCE_DIR}/tests/services)
set(obstacles "$<TARGET_FILE:xhmap-obstacles> --config ${service_config}/obstacle.yaml --domain {domain}")
set(tilt "$<TARGET_FILE:xhmap-tilt> --config ${service_config}/tilt.yaml --domain {domain}")
xhmap_interop_test(NAME interop_cyclone_graph_obstacles ARGS ${fastdds_env} --a-stop-after-b
  --a "${obstacles}"
  --b "${peer} recv-graph --domain {domain} --topic rt/obstacles/grid --node /xhmap/obstacles --enclave /xhmap/obstacles --timeout 30"
  --b-match "^OK ParticipantEntitiesInfo /xhmap/obstacles: 5 writer and 2 reader gids .* enclave \"/xhmap/obstacles\"$"
  --b-match "^WRITER [0-9a-f]{32} rt/obstacles/grid$"
  --b-match "^WRITER [0-9a-f]{32} rt/obstacles/disc_map$"
  --b-match "^READER [0-9a-f]{32} rt/stereo/disparity$")
xhmap_interop_test(NAME interop_cyclone_graph_camera ARGS ${fastdds_env} --a-stop-after-b
  --a "$<TARGET_FILE:xhmap-camera> --config ${service_config}/camera.yaml --domain {domain}"
  --b "${peer} recv-graph --domain {domain} --topic rt/stereo/disparity --node /xhmap/camera --enclave /xhmap/camera --timeout 30"
  --b-match "^OK ParticipantEntitiesInfo /xhmap/camera: 3 writer and 0 reader gids "
  --b-match "^WRITER [0-9a-f]{32} rt/stereo/disparity$"
  --b-match "^WRITER [0-9a-f]{32} rt/tf_static$")
xhmap_interop_test(NAME interop_cyclone_graph_tilt ARGS ${fastdds_env} --a-stop-after-b
  --a "${tilt}"
  --b "${peer} recv-graph --domain {domain} --topic rt/tilt/imu --node /xhmap/tilt --enclave /xhmap/tilt --timeout 30"
  --b-match "^OK ParticipantEntitiesInfo /xhmap/tilt: 3 writer and 0 reader gids "
  --b-match "^WRITER [0-9a-f]{32} rt/tf_static$")
# A Python listener (its grid reader; it gives up with status 3 once the
# peer is long done, no grid being published).
xhmap_interop_test(NAME interop_cyclone_graph_python_listener ARGS ${fastdds_env}
  --env PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python
  --a "${Python3_EXECUTABLE} -m xhmap_listener grid --domain {domain} --timeout 10"
  --a-expect 3
  --b "${peer} recv-graph --domain {domain} --topic rt/obstacles/grid --node /xhmap/listener --enclave /xhmap/listener --timeout 8"
  --b-match "^OK ParticipantEntitiesInfo /xhmap/listener: 0 writer and 1 reader gids "
  --b-match "^READER [0-9a-f]{32} rt/obstacles/grid$")
# The checks can fail: another enclave is a mismatch, another node is never announced.
xhmap_interop_test(NAME interop_cyclone_graph_rejects_enclave ARGS ${fastdds_env} --a-stop-after-b
  --a "${tilt}"
  --b "${peer} recv-graph --domain {domain} --topic rt/tilt/imu --node /xhmap/tilt --enclave /other --timeout 5"
  --b-expect 1
  --b-match "^MISMATCH ParticipantEntitiesInfo /xhmap/tilt: enclave: expected \"/other\", got \"/xhmap/tilt\"")
xhmap_interop_test(NAME interop_cyclone_graph_unknown_node ARGS ${fastdds_env} --a-stop-after-b
  --a "${tilt}"
  --b "${peer} recv-graph --domain {domain} --topic rt/tilt/imu --node /xhmap/camera --timeout 5"
  --b-expect 3
  --b-match "^TIMEOUT ParticipantEntitiesInfo /xhmap/camera: no announcement of /xhmap/camera")
