# Reading text input safely: a line reader with a length bound, header only
# and std only, for the CSV readers of any layer.
add_library(xhmap_text INTERFACE)
target_link_libraries(xhmap_text INTERFACE xhmap_geometry)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_text_test SOURCES bounded_line_test.cpp LIBRARIES xhmap_text)
endif()
