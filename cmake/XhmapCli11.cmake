# CLI11, the command-line parser of every program: header only, Debian
# libcli11-dev (scripts/setup.sh). Provides the target CLI11::CLI11, from the
# package's CMake config or, where a copy of the headers has none, from
# CLI/CLI.hpp on the include path.
find_package(CLI11 2.1 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(XHMAP_CLI11_INCLUDE_DIR CLI/CLI.hpp)
  if(NOT XHMAP_CLI11_INCLUDE_DIR)
    message(FATAL_ERROR "CLI11 not found: install libcli11-dev (scripts/setup.sh)")
  endif()
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${XHMAP_CLI11_INCLUDE_DIR})
endif()
