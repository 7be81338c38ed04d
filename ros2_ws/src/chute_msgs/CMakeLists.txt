cmake_minimum_required(VERSION 3.16)
project(chute_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Attitude.msg"
  "msg/Altitude.msg"
  "msg/AutopilotStatus.msg"
  "msg/RecoveryCommand.msg"
  "msg/TriggerStatus.msg"
  "msg/FireEvent.msg"
  "msg/RocketState.msg"
  "msg/TrainState.msg"
  "msg/CanopyState.msg"
  "msg/UavState.msg"
  "msg/MemberLoad.msg"
  "msg/LineTensions.msg"
  "msg/LoadEvent.msg"
  "msg/PlantDiagnostics.msg"
  "msg/Velocity.msg"
  "msg/TrainRatings.msg"
  DEPENDENCIES std_msgs builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
