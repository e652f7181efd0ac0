# heed_interfaces: the ROS 2 interface package a robot's workspace builds for
# Heed (docs/robot-link.md, "The robot side"). Built by colcon in the robot's
# workspace, not by Heed's own build:
#   cp -r heed_interfaces ~/ros2_ws/src/ && cd ~/ros2_ws && colcon build --packages-select heed_interfaces
cmake_minimum_required(VERSION 3.8)
project(heed_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "action/ExecuteTask.action"
  "srv/CheckTask.srv"
  DEPENDENCIES action_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
