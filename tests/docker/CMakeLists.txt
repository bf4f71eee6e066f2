# The docker-compose deployment end to end (label docker): compose_test.py
# (also run by scripts/compose.sh test) checks the compose file's restart
# policies and non-root users (deployment_checks.py), builds the image
# (docker/Dockerfile) and checks its HEALTHCHECK, starts docker/compose.yaml
# on a random domain, checks with xhmap_service_probe from the host that the
# grids mark the default scene's obstacles (check_grids.py) and that each
# service runs non-root and passes its health command, stops it, and checks
# that no container and no shared-memory file is left. Each engine step is a
# scripts/compose.sh subcommand.
#
# XHMAP_TEST_DOCKER defaults to ON where docker or podman is installed or
# apt can install podman (the script then installs it). OFF still registers
# the test, disabled, so that ctest lists it as not run.
find_program(XHMAP_CONTAINER_CLI NAMES docker podman)
set(xhmap_docker_default OFF)
set(xhmap_docker_why "neither docker nor podman is installed, and apt has no podman")
if(XHMAP_CONTAINER_CLI)
  set(xhmap_docker_default ON)
  set(xhmap_docker_why "found ${XHMAP_CONTAINER_CLI}")
else()
  find_program(XHMAP_APT_CACHE NAMES apt-cache)
  if(XHMAP_APT_CACHE)
    execute_process(COMMAND ${XHMAP_APT_CACHE} policy podman
      OUTPUT_VARIABLE xhmap_podman_policy ERROR_QUIET)
    if(xhmap_podman_policy MATCHES "Candidate: [0-9]")
      set(xhmap_docker_default ON)
      set(xhmap_docker_why "apt can install podman")
    endif()
  endif()
endif()
option(XHMAP_TEST_DOCKER "Run the docker-compose deployment test (label docker)"
       ${xhmap_docker_default})
message(STATUS "xhmap: docker deployment test ${XHMAP_TEST_DOCKER} "
               "(default ${xhmap_docker_default}: ${xhmap_docker_why})")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docker_compose
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.py
          --probe $<TARGET_FILE:xhmap_service_probe>)
# The first run on a machine also makes the base image and compiles the
# services inside the image; later runs reuse the engine's layer cache.
# The same deployment secured (docker/compose.secure.yaml), after the first
# has built the image.
add_test(NAME docker_compose_secure
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.py
          --probe $<TARGET_FILE:xhmap_service_probe> --secure)
set_tests_properties(docker_compose docker_compose_secure PROPERTIES LABELS docker TIMEOUT 3600
  RUN_SERIAL TRUE ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
set_tests_properties(docker_compose_secure PROPERTIES DEPENDS docker_compose)
if(NOT XHMAP_TEST_DOCKER)
  set_tests_properties(docker_compose docker_compose_secure PROPERTIES DISABLED TRUE)
endif()
