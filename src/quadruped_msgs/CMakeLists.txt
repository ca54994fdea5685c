cmake_minimum_required(VERSION 3.5)
project(quadruped_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/LegState.msg"
  "msg/JointCommand.msg"
  "msg/LegCommand.msg"
  "msg/PhaseState.msg"
  "msg/Modulation.msg"
  DEPENDENCIES builtin_interfaces std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
