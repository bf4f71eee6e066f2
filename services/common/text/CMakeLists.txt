# Reading text input safely: a line reader with a length bound, header only
# and std only, for the CSV readers of any layer.
add_library(xhmap_text INTERFACE)
target_include_directories(xhmap_text INTERFACE ${PROJECT_SOURCE_DIR})

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_text_test SOURCES bounded_line_test.cpp LIBRARIES xhmap_text)
endif()
