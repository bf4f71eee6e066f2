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
  cyclone_peer.c cyclone_peer_args.c cyclone_peer_disparity.c cyclone_peer_grid.c
  cyclone_peer.h interop_pattern.h)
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
set(fastdds_env --env FASTRTPS_DEFAULT_PROFILES_FILE=${XHMAP_QOS_PROFILES_FILE})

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
