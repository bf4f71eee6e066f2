# The RAII layer over Fast DDS shared by every service: participant, typed
# writer and reader from XML profile names, status-event counting, ROS 2
# environment variables, DDS Security (ROS_SECURITY_*, and what is wrong with
# a refused keystore: OpenSSL), the ROS 2 graph (ros_discovery_info), and stop
# on SIGINT/SIGTERM.
xhmap_add_library(NAME xhmap_dds
  SOURCES participant.cpp endpoints.cpp events.cpp environment.cpp stop_signal.cpp security.cpp
      keystore_check.cpp ros_graph.cpp raw_reader.cpp sequence_checks.cpp shm_cleanup.cpp
      socket_buffers.cpp
  PUBLIC xhmap_msgs fastrtps fastcdr Threads::Threads
  PRIVATE xhmap_text OpenSSL::Crypto)
# Position independent: the Python listeners' shared library links it.
set_target_properties(xhmap_dds PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_dds_environment_test SOURCES environment_test.cpp
                  LIBRARIES xhmap_dds)
  xhmap_add_gtest(NAME xhmap_dds_security_test SOURCES security_test.cpp LIBRARIES xhmap_dds)
  # Keys of scripts/security.sh made at test time (openssl), then spoiled.
  xhmap_add_gtest(NAME xhmap_dds_keystore_check_test SOURCES keystore_check_test.cpp
                  LIBRARIES xhmap_dds xhmap_test_support)
  target_compile_definitions(xhmap_dds_keystore_check_test PRIVATE
    XHMAP_SECURITY_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/security.sh")
  xhmap_add_gtest(NAME xhmap_dds_ros_graph_test SOURCES ros_graph_test.cpp
                  LIBRARIES xhmap_dds xhmap_test_support)
  xhmap_add_gtest(NAME xhmap_dds_test
                  SOURCES events_test.cpp stop_signal_test.cpp
                  LIBRARIES xhmap_dds)
  xhmap_add_gtest(NAME xhmap_dds_socket_buffers_test SOURCES socket_buffers_test.cpp
                  LIBRARIES xhmap_dds xhmap_test_support)
  target_compile_definitions(xhmap_dds_socket_buffers_test PRIVATE
    XHMAP_QOS_PROFILES_FILE="${XHMAP_QOS_PROFILES_FILE}")
  xhmap_add_gtest(NAME xhmap_dds_shm_cleanup_test SOURCES shm_cleanup_test.cpp
                  LIBRARIES xhmap_dds xhmap_test_support)
endif()
