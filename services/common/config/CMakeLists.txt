# The one library that reads YAML: turns files into Dictionary views that
# option factories read typed values from.
add_library(xhmap_config STATIC dictionary.cpp frame_id_option.cpp)
target_include_directories(xhmap_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_config PRIVATE yaml-cpp xhmap_geometry)
xhmap_target_warnings(xhmap_config)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_config_test SOURCES dictionary_test.cpp frame_id_option_test.cpp LIBRARIES xhmap_config xhmap_test_support)
endif()
