cmake_minimum_required(VERSION 3.8)
project(cds_reach_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/DsState.msg"
  "msg/ObjectEstimate.msg"
  "msg/ObjectEstimates.msg"
  "msg/ObstacleTag.msg"
  "msg/ObstacleTags.msg"
  "msg/TaskSegment.msg"
  "msg/SimGroundTruth.msg"
  "msg/Perturbation.msg"
  DEPENDENCIES std_msgs geometry_msgs
)

include(cmake/mend_pypi_wheels.cmake)
cds_reach_mend_pypi_wheels(std_msgs geometry_msgs builtin_interfaces)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
