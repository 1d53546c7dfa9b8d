# A ROS 2 interface package `cairn` with Cairn's messages (not part of Cairn's own build: build it
# with colcon in a ROS 2 workspace). The .msg files mirror idl/cairn_msgs.idl.
cmake_minimum_required(VERSION 3.16)
project(cairn)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  msg/RgbdFrame.msg
  msg/LandmarkCluster.msg
  msg/Keyframe.msg
  msg/Constraint.msg
  msg/KeyframePose.msg
  msg/OptimizedPoses.msg
  msg/StreamSequence.msg
  msg/NodeStatus.msg
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
