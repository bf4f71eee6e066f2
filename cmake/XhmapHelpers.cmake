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
  gtest_discover_tests(${ARG_NAME}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
               ENVIRONMENT "XHMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# The environment of a Python test: the shared test code (tests/support,
# package xhmap_testing) on the path, and no bytecode written into the tree.
set(XHMAP_PYTHON_TEST_SUPPORT_DIR ${PROJECT_SOURCE_DIR}/tests/support)
set(XHMAP_PYTHON_TEST_ENV
    PYTHONPATH=${XHMAP_PYTHON_TEST_SUPPORT_DIR}
    PYTHONDONTWRITEBYTECODE=1)

# xhmap_add_peer_pair_test(NAME name LABEL label ARGS ...)
# One ctest entry running tests/interop/run_peer_pair.py, which starts two
# DDS peer processes on a fresh random domain (loopback only) and checks
# their output; ARGS are the runner's options.
function(xhmap_add_peer_pair_test)
  cmake_parse_arguments(ARG "" "NAME;LABEL" "ARGS" ${ARGN})
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME ${ARG_NAME}
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/interop/run_peer_pair.py
            --timeout 60 ${ARG_ARGS})
  set_tests_properties(${ARG_NAME} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT 90
    ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
endfunction()
