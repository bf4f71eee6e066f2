# The one library that reads YAML: turns files into Dictionary views that
# option factories read typed values from.
xhmap_add_library(NAME xhmap_config
  SOURCES dictionary.cpp frame_id_option.cpp replay_option.cpp
  PUBLIC xhmap_mcap
  PRIVATE yaml-cpp xhmap_geometry)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_config_test SOURCES dictionary_test.cpp frame_id_option_test.cpp replay_option_test.cpp LIBRARIES xhmap_config xhmap_test_support)
endif()
