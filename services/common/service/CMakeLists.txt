# What every service executable shares: the 'dds:' options section, the
# command line, the 1 Hz diagnostics publisher and the tf_static message.
xhmap_add_library(NAME xhmap_service
  SOURCES service_options.cpp diagnostics.cpp transforms.cpp recording_player.cpp
  PUBLIC xhmap_dds xhmap_config xhmap_mcap xhmap_msgs xhmap_program xhmap_command_line xhmap_geometry
  PRIVATE xhmap_health)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_service_options_test SOURCES service_options_test.cpp
                  LIBRARIES xhmap_service xhmap_test_support)
  xhmap_add_gtest(NAME xhmap_service_diagnostics_test SOURCES diagnostics_test.cpp
                  LIBRARIES xhmap_service)
  xhmap_add_gtest(NAME xhmap_service_main_test SOURCES service_main_test.cpp
                  LIBRARIES xhmap_service xhmap_test_support)
endif()
