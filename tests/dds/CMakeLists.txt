# DDS-level tests: type names, and samples exchanged between processes over
# the localhost-only profile on a random domain per run.
xhmap_add_gtest(NAME xhmap_type_names_test SOURCES type_names_test.cpp LIBRARIES xhmap_msgs)

add_executable(xhmap_fastdds_peer fastdds_peer.cpp)
target_link_libraries(xhmap_fastdds_peer PRIVATE xhmap_dds xhmap_msgs)
target_include_directories(xhmap_fastdds_peer PRIVATE ${PROJECT_SOURCE_DIR})
xhmap_target_warnings(xhmap_fastdds_peer)
