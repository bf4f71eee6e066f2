# xhmap-record: records DDS topics into an MCAP file as rosbag2's MCAP
# storage writes it (the file format itself: services/common/mcap).

# The ROS 2 message definitions stored as schemas: the standard types of
# msg/ and the project's own, compiled into a table.
set(record_msg_files
  msg/builtin_interfaces/Time.msg
  msg/std_msgs/Header.msg
  msg/geometry_msgs/Point.msg
  msg/geometry_msgs/Vector3.msg
  msg/geometry_msgs/Quaternion.msg
  msg/geometry_msgs/Pose.msg
  msg/nav_msgs/MapMetaData.msg
  msg/nav_msgs/OccupancyGrid.msg
  msg/sensor_msgs/Image.msg
  msg/sensor_msgs/RegionOfInterest.msg
  msg/sensor_msgs/Imu.msg
  msg/stereo_msgs/DisparityImage.msg
  msg/diagnostic_msgs/KeyValue.msg
  msg/diagnostic_msgs/DiagnosticStatus.msg
  msg/diagnostic_msgs/DiagnosticArray.msg
  ${PROJECT_SOURCE_DIR}/clients/ros2/xhmap_msgs/msg/XHMap.msg
  ${PROJECT_SOURCE_DIR}/clients/ros2/xhmap_msgs/msg/Obstacle.msg
  ${PROJECT_SOURCE_DIR}/clients/ros2/xhmap_msgs/msg/ObstacleArray.msg)
list(TRANSFORM record_msg_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ REGEX "^msg/")
list(JOIN record_msg_files "|" record_msg_list)
set(message_texts_cpp ${CMAKE_CURRENT_BINARY_DIR}/message_texts.cpp)
add_custom_command(OUTPUT ${message_texts_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${message_texts_cpp} "-DFILES=${record_msg_list}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_msg_files.cmake
  DEPENDS ${record_msg_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_msg_files.cmake
  COMMENT "Embedding the ROS 2 message definitions" VERBATIM)
xhmap_add_library(NAME xhmap_message_definitions
  SOURCES message_definition.cpp ${message_texts_cpp})

# Which topics can be recorded, with their types and QoS.
xhmap_add_library(NAME xhmap_recorded_topics SOURCES recorded_topics.cpp PRIVATE xhmap_dds)

# Raw readers of those topics, taken on the owner's thread (the recorder's
# and xhmap-foxglove's).
xhmap_add_library(NAME xhmap_topic_readers SOURCES topic_readers.cpp
  PUBLIC xhmap_recorded_topics xhmap_dds)

add_executable(xhmap-record record_main.cpp recorder.cpp)
target_link_libraries(xhmap-record
  PRIVATE xhmap_mcap xhmap_message_definitions xhmap_topic_readers xhmap_recorded_topics
          xhmap_dds xhmap_program xhmap_command_line)
xhmap_target_warnings(xhmap-record)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_message_definition_test SOURCES message_definition_test.cpp
                  LIBRARIES xhmap_message_definitions)
  xhmap_add_gtest(NAME xhmap_recorded_topics_test SOURCES recorded_topics_test.cpp
                  LIBRARIES xhmap_recorded_topics xhmap_message_definitions)
endif()
