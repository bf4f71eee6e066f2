# The status file a service's diagnostics leave for a container health
# check, and xhmap-health, the check. Std only (and the text helpers).
xhmap_add_library(NAME xhmap_health
  SOURCES health_file.cpp
  PRIVATE xhmap_text)

add_executable(xhmap-health health_check_main.cpp)
target_link_libraries(xhmap-health PRIVATE xhmap_health xhmap_program xhmap_command_line)
xhmap_target_warnings(xhmap-health)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_health_file_test SOURCES health_file_test.cpp
                  LIBRARIES xhmap_health xhmap_test_support)
endif()
