# Project-wide helpers: warning flags, libraries and test registration.

# Turns on the project's warning set for code we write, as errors (generated
# message code never calls this). -DXHMAP_WERROR=OFF keeps warnings as warnings, for a
# compiler newer than the ones the project is built with.
option(XHMAP_WERROR "Warnings in project code are errors" ON)

function(xhmap_target_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>
    $<$<BOOL:${XHMAP_WERROR}>:-Werror>)
endfunction()

# xhmap_add_library(NAME name SOURCES ... [PUBLIC libs...] [PRIVATE libs...])
# A static library of project code: its users include its headers from the
# project root ("services/..."), it links the given libraries and builds
# with the warning set.
function(xhmap_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${ARG_NAME} STATIC ${ARG_SOURCES})
  target_include_directories(${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${ARG_NAME} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  xhmap_target_warnings(${ARG_NAME})
endfunction()

# xhmap_add_gtest(NAME name SOURCES ... LIBRARIES ... [LABELS unit] [TIMEOUT s])
# Builds one GoogleTest executable and registers each test case with ctest.
function(xhmap_add_gtest)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main)
  xhmap_target_warnings(${ARG_NAME})
  # NO_PRETTY_VALUES: a parameterised test's name ends in its index, not in
  # its parameter's bytes (which carry padding and change from run to run).
  gtest_discover_tests(${ARG_NAME}
    DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
               ENVIRONMENT "XHMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# The environment of a Python test: the shared test code (tests/support,
# package xhmap_testing) on the path, and no bytecode written into the tree.
set(XHMAP_PYTHON_TEST_SUPPORT_DIR ${PROJECT_SOURCE_DIR}/tests/support)
set(XHMAP_PYTHON_TEST_ENV
    PYTHONPATH=${XHMAP_PYTHON_TEST_SUPPORT_DIR}
    PYTHONDONTWRITEBYTECODE=1)

# xhmap_add_peer_pair_test(NAME name LABEL label [ARGS ...] [SAMPLE ... (an exchange)])
# One ctest entry running tests/interop/run_peer_pair.py, which starts two
# DDS peer processes on a fresh random domain (loopback only) and checks
# their output; ARGS are the runner's options, and SAMPLE with the keywords
# of xhmap_peer_pair_args (below) adds those of one of the usual exchanges.
function(xhmap_add_peer_pair_test)
  set(exchange SAMPLE WRITER READER WRITER_OPTIONS READER_OPTIONS CORRUPT MISMATCH)
  cmake_parse_arguments(ARG "" "NAME;LABEL;${exchange}" "ARGS" ${ARGN})
  if(ARG_SAMPLE)
    set(exchange_args "")
    foreach(keyword IN LISTS exchange)
      if(DEFINED ARG_${keyword})
        list(APPEND exchange_args ${keyword} "${ARG_${keyword}}")
      endif()
    endforeach()
    xhmap_peer_pair_args(pair ${exchange_args})
    list(APPEND ARG_ARGS ${pair})
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME ${ARG_NAME}
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/interop/run_peer_pair.py
            --timeout 60 ${ARG_ARGS})
  set_tests_properties(${ARG_NAME} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT 90
    ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endfunction()

# xhmap_peer_pair_args(out SAMPLE grid|disparity WRITER program READER program
#                      [WRITER_OPTIONS s] [READER_OPTIONS s] [CORRUPT field MISMATCH regex])
# The run_peer_pair.py options of the exchanges tests/dds and tests/interop
# run between peers of either vendor (the samples of
# tests/interop/interop_pattern.h); the options strings are added to the
# peers' command lines.
# grid (rt/obstacles/grid, map profile): the reader starts 1 s after the
# writer's last write and must still get the grid from the writer's
# transient-local history.
# disparity (rt/stereo/disparity, sensor_data): the reader is up first, the
# writer streams once it matches and the reader must see three intact frames.
# With CORRUPT the writer spoils that field and the reader must reject the
# sample with a message that MISMATCH matches after "MISMATCH <type> ".
function(xhmap_peer_pair_args out)
  cmake_parse_arguments(ARG ""
    "SAMPLE;WRITER;READER;WRITER_OPTIONS;READER_OPTIONS;CORRUPT;MISMATCH" "" ${ARGN})
  set(writer_options "${ARG_WRITER_OPTIONS}")
  set(reader_options "${ARG_READER_OPTIONS}")
  if(ARG_CORRUPT)
    string(APPEND writer_options " --corrupt ${ARG_CORRUPT}")
  endif()
  if(ARG_SAMPLE STREQUAL "grid")
    set(topic rt/obstacles/grid)
    set(type OccupancyGrid)
    set(intact "37x23 ")
  elseif(ARG_SAMPLE STREQUAL "disparity")
    set(topic rt/stereo/disparity)
    set(type DisparityImage)
    set(intact "640x480 32FC1 ")
    if(NOT ARG_CORRUPT)
      string(APPEND reader_options " --count 3")
    endif()
  else()
    message(FATAL_ERROR "xhmap_peer_pair_args: SAMPLE is grid or disparity, not '${ARG_SAMPLE}'")
  endif()
  set(writer "${ARG_WRITER} send-${ARG_SAMPLE} --domain {domain} --topic ${topic} ${writer_options}")
  set(reader "${ARG_READER} recv-${ARG_SAMPLE} --domain {domain} --topic ${topic} ${reader_options}")
  # Side a starts first, side b once a prints the marker; 'checked' is the reader's side.
  if(ARG_SAMPLE STREQUAL "grid")
    set(args --a "${writer}" --b "${reader}" --b-after "^WROTE ")
    set(checked b)
  else()
    set(args --a "${reader}" --b "${writer}" --b-after "^READY ")
    set(checked a)
  endif()
  if(ARG_CORRUPT)
    list(APPEND args --${checked}-expect 1 --${checked}-match "^MISMATCH ${type} ${ARG_MISMATCH}")
  else()
    if(ARG_SAMPLE STREQUAL "grid")
      list(APPEND args --b-delay 1.0)
    endif()
    list(APPEND args --${checked}-match "^OK ${type} ${intact}")
  endif()
  set(${out} ${args} PARENT_SCOPE)
endfunction()
