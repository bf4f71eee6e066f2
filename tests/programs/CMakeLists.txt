# The command line of every program, run as built (see
# services/common/program/command_line.h).
xhmap_add_gtest(NAME xhmap_command_lines_test SOURCES command_line_test.cpp
                LIBRARIES xhmap_test_support)
set(programs xhmap-camera xhmap-tilt xhmap-obstacles xhmap-grid-viewer xhmap-grid-demo
             xhmap-calibrate xhmap-detect xhmap-match xhmap-evaluate xhmap-scene xhmap-ukf-filter xhmap-ukf-sim xhmap_fastdds_peer
             xhmap_raw_publisher xhmap_service_probe)
if(XHMAP_BUILD_BENCHMARKS)
  list(APPEND programs xhmap_latency_probe)
endif()
foreach(program ${programs})
  string(TOUPPER ${program} macro)
  string(REGEX REPLACE "^XHMAP[-_]" "" macro ${macro})
  string(REPLACE "-" "_" macro ${macro})
  add_dependencies(xhmap_command_lines_test ${program})
  target_compile_definitions(xhmap_command_lines_test PRIVATE
    XHMAP_${macro}_BINARY="$<TARGET_FILE:${program}>")
endforeach()
