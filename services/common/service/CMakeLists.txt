# What every service executable shares: the 'dds:' options section, the
# command line, the 1 Hz diagnostics publisher and the tf_static message.
add_library(xhmap_service STATIC service_options.cpp diagnostics.cpp transforms.cpp)
target_include_directories(xhmap_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_service PUBLIC xhmap_dds xhmap_config xhmap_msgs xhmap_program
                                           xhmap_command_line xhmap_geometry PRIVATE xhmap_health)
xhmap_target_warnings(xhmap_service)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_service_options_test SOURCES service_options_test.cpp
                  LIBRARIES xhmap_service xhmap_test_support)
  xhmap_add_gtest(NAME xhmap_service_diagnostics_test SOURCES diagnostics_test.cpp
                  LIBRARIES xhmap_service)
  xhmap_add_gtest(NAME xhmap_service_main_test SOURCES service_main_test.cpp
                  LIBRARIES xhmap_service xhmap_test_support)
endif()
