cmake_minimum_required(VERSION 3.8)
project(tf2_msgs)

# Only TFMessage, for rclpy where no ROS install provides tf2_msgs (launch_scripts/setup.sh
# builds this only when `import tf2_msgs` fails).
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

include(${CMAKE_CURRENT_SOURCE_DIR}/../../msgs/cmake/mend_pypi_wheels.cmake)
cds_reach_mend_pypi_wheels(std_msgs geometry_msgs builtin_interfaces)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
