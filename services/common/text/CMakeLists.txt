# Reading text input safely, header only and std only, for the CSV readers
# and command lines of any layer: a line reader with a length bound, and
# trimming, splitting and strict number parsing of fields.
add_library(xhmap_text INTERFACE)
target_include_directories(xhmap_text INTERFACE ${PROJECT_SOURCE_DIR})

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_text_test SOURCES bounded_line_test.cpp fields_test.cpp LIBRARIES xhmap_text)
endif()
