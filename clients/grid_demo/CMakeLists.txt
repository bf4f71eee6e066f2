add_executable(xhmap-grid-demo grid_demo_main.cpp)
target_link_libraries(xhmap-grid-demo PRIVATE xhmap_dds xhmap_msgs)
xhmap_target_warnings(xhmap-grid-demo)
