# Service-level benchmark: latency probe (run by run_service_benchmarks.sh).
add_executable(xhmap_latency_probe latency_probe.cpp)
target_link_libraries(xhmap_latency_probe PRIVATE xhmap_dds xhmap_msgs xhmap_service
                                                  xhmap_scene_options xhmap_command_line)
xhmap_target_warnings(xhmap_latency_probe)
# Stage by stage transport probe (run_transport_probe.sh).
add_executable(xhmap_transport_probe transport_probe.cpp)
target_link_libraries(xhmap_transport_probe PRIVATE xhmap_dds xhmap_msgs xhmap_command_line)
xhmap_target_warnings(xhmap_transport_probe)
