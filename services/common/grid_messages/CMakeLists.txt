# The grid and the XH-map <-> their messages (nav_msgs/OccupancyGrid,
# xhmap_msgs/XHMap), both ways: linked by nodes and clients, never by cores.
xhmap_add_library(NAME xhmap_grid_messages
  SOURCES grid_messages.cpp
  PUBLIC xhmap_grid xhmap_geometry xhmap_msgs)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_grid_messages_test
    SOURCES grid_messages_test.cpp
    LIBRARIES xhmap_grid_messages)
endif()
