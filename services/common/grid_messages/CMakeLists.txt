# The grid and the XH-map <-> their messages (nav_msgs/OccupancyGrid,
# xhmap_msgs/XHMap), both ways: linked by nodes and clients, never by cores.
add_library(xhmap_grid_messages STATIC grid_messages.cpp)
target_include_directories(xhmap_grid_messages PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_grid_messages PUBLIC xhmap_grid xhmap_geometry xhmap_msgs)
xhmap_target_warnings(xhmap_grid_messages)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_grid_messages_test
    SOURCES grid_messages_test.cpp
    LIBRARIES xhmap_grid_messages)
endif()
