# ROS 2 interface package (built with colcon in a ROS 2 workspace, not part
# of the xhmap CMake build). Field for field the same as idl/xhmap_msgs.
cmake_minimum_required(VERSION 3.8)
project(xhmap_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/XHMap.msg
  msg/Obstacle.msg
  msg/ObstacleArray.msg
  DEPENDENCIES std_msgs geometry_msgs)
ament_package()
