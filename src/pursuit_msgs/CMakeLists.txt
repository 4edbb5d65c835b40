cmake_minimum_required(VERSION 3.8)
project(pursuit_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Cell.msg"
  "msg/PredatorState.msg"
  "msg/EvaderState.msg"
  "msg/WorldState.msg"
  "msg/Observation.msg"
  "msg/Sighting.msg"
  "msg/SightingArray.msg"
  "msg/EvaderAttributes.msg"
  "msg/AttributeArray.msg"
  "msg/TeamAssignment.msg"
  "msg/TeamAssignmentArray.msg"
  "msg/PredatorAction.msg"
  "msg/CaptureEvent.msg"
  DEPENDENCIES builtin_interfaces std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
