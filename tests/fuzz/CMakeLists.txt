# libFuzzer targets (-DXHMAP_FUZZ=ON, clang): one per input that reaches
# the project from outside (received samples, disparity files, YAML, CSV).
# Each is a ctest (label fuzz) that runs XHMAP_FUZZ_SMOKE_RUNS inputs (at
# most 30 s) from its seeds in tests/fuzz/corpus/<corpus>/; scripts/fuzz.sh
# runs them long. New inputs go to BUILD/tests/fuzz/corpus/<target>/ (long
# runs) and BUILD/tests/fuzz/smoke-corpus/<target>/ (ctest, so that a grown
# long-run corpus does not slow it down), crashing inputs to
# BUILD/tests/fuzz/artifacts/, never into the source tree.
set(XHMAP_FUZZ_SMOKE_RUNS 20000 CACHE STRING "Inputs each fuzz ctest runs")

set(xhmap_fuzz_targets)

# xhmap_add_fuzzer(NAME name SOURCES ... LIBRARIES ... [CORPUS dir] [SEED_DIRS ...])
# CORPUS names the seed folder below corpus/ (default: NAME); SEED_DIRS are
# further read-only seed folders.
function(xhmap_add_fuzzer)
  cmake_parse_arguments(ARG "" "NAME;CORPUS" "SOURCES;LIBRARIES;SEED_DIRS" ${ARGN})
  if(NOT ARG_CORPUS)
    set(ARG_CORPUS ${ARG_NAME})
  endif()
  set(target xhmap_fuzz_${ARG_NAME})
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  xhmap_target_warnings(${target})

  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${ARG_CORPUS} ${ARG_SEED_DIRS})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${ARG_NAME})
  set(smoke_work ${CMAKE_CURRENT_BINARY_DIR}/smoke-corpus/${ARG_NAME})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  file(MAKE_DIRECTORY ${work} ${smoke_work} ${artifacts})
  # What scripts/fuzz.sh reads to run the target, one per line: executable,
  # work corpus, seed folders.
  string(REPLACE ";" "\n" seed_lines "${seeds}")
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/targets/${ARG_NAME}
       CONTENT "$<TARGET_FILE:${target}>\n${work}\n${seed_lines}\n")
  set(xhmap_fuzz_targets ${xhmap_fuzz_targets} ${target} PARENT_SCOPE)

  if(BUILD_TESTING)
    add_test(NAME fuzz_${ARG_NAME}
      COMMAND ${target} -runs=${XHMAP_FUZZ_SMOKE_RUNS} -max_total_time=30 -timeout=10
              -rss_limit_mb=2048 -print_final_stats=1
              -artifact_prefix=${artifacts}/${ARG_NAME}- ${smoke_work} ${seeds})
    set_tests_properties(fuzz_${ARG_NAME} PROPERTIES LABELS fuzz TIMEOUT 90)
  endif()
endfunction()

set(message_libraries xhmap_dds xhmap_msgs)

xhmap_add_fuzzer(NAME disparity_image SOURCES disparity_image_fuzzer.cpp
                 LIBRARIES ${message_libraries} xhmap_obstacle_conversions)
xhmap_add_fuzzer(NAME imu SOURCES imu_fuzzer.cpp
                 LIBRARIES ${message_libraries} xhmap_obstacle_conversions
                           xhmap_listener_conversions)
xhmap_add_fuzzer(NAME occupancy_grid SOURCES occupancy_grid_fuzzer.cpp
                 LIBRARIES ${message_libraries} xhmap_grid_text xhmap_grid_snapshots
                           xhmap_grid_messages
                           xhmap_listener_conversions)
xhmap_add_fuzzer(NAME service_probe CORPUS occupancy_grid SOURCES service_probe_fuzzer.cpp
                 LIBRARIES ${message_libraries} xhmap_grid xhmap_command_line)
xhmap_add_fuzzer(NAME obstacle_array SOURCES obstacle_array_fuzzer.cpp
                 LIBRARIES ${message_libraries} xhmap_grid_text xhmap_grid_snapshots
                           xhmap_listener_conversions)
xhmap_add_fuzzer(NAME diagnostic_array SOURCES diagnostic_array_fuzzer.cpp
                 LIBRARIES ${message_libraries} xhmap_listener_conversions)
xhmap_add_fuzzer(NAME xhmap SOURCES xhmap_fuzzer.cpp
                 LIBRARIES ${message_libraries} xhmap_grid_snapshots xhmap_grid_messages)
xhmap_add_fuzzer(NAME disparity_pfm SOURCES disparity_pfm_fuzzer.cpp
                 LIBRARIES xhmap_disparity_io)
xhmap_add_fuzzer(NAME disparity_png SOURCES disparity_png_fuzzer.cpp
                 LIBRARIES xhmap_disparity_io)
xhmap_add_fuzzer(NAME mcap SOURCES mcap_fuzzer.cpp LIBRARIES xhmap_mcap)
xhmap_add_fuzzer(NAME config SOURCES config_fuzzer.cpp
                 LIBRARIES xhmap_config xhmap_service xhmap_camera_options
                           xhmap_camera_service_options xhmap_tilt_options
                           xhmap_obstacle_options xhmap_xh_options xhmap_scene_options
                 SEED_DIRS ${XHMAP_CONFIG_DIR})
target_compile_definitions(xhmap_fuzz_config PRIVATE XHMAP_CONFIG_DIR="${XHMAP_CONFIG_DIR}")
xhmap_add_fuzzer(NAME tilt_csv SOURCES tilt_csv_fuzzer.cpp LIBRARIES xhmap_tilt)
xhmap_add_fuzzer(NAME ukf_csv SOURCES ukf_csv_fuzzer.cpp LIBRARIES xhmap_ukf_tools xhmap_text)
xhmap_add_fuzzer(NAME foxglove_request SOURCES foxglove_request_fuzzer.cpp
                 LIBRARIES xhmap_foxglove_protocol)

# All fuzz targets at once (scripts/fuzz.sh builds this).
add_custom_target(xhmap_fuzzers DEPENDS ${xhmap_fuzz_targets})

# Writes the seed corpora; see make_seeds.cpp.
add_executable(xhmap_fuzz_make_seeds make_seeds.cpp)
target_include_directories(xhmap_fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_fuzz_make_seeds PRIVATE xhmap_msgs xhmap_disparity_io xhmap_mcap)
xhmap_target_warnings(xhmap_fuzz_make_seeds)
