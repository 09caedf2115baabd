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

# Mend for the ROS 2 Jazzy wheels on PyPI: their exported
# *__rosidl_generator_py targets name include folders of the machine the wheels
# were built on. Only where such a folder does not exist are the include folders
# reset to this machine's Python and NumPy; a normal ROS install is untouched.
get_property(_cds_targets DIRECTORY PROPERTY IMPORTED_TARGETS)
set(_cds_broken "")
foreach(_dep std_msgs geometry_msgs builtin_interfaces)
  if(TARGET ${_dep}::${_dep}__rosidl_generator_py)
    get_target_property(_dirs ${_dep}::${_dep}__rosidl_generator_py INTERFACE_INCLUDE_DIRECTORIES)
    foreach(_d IN LISTS _dirs)
      if(_d AND NOT EXISTS "${_d}")
        list(APPEND _cds_broken ${_dep}::${_dep}__rosidl_generator_py)
        break()
      endif()
    endforeach()
  endif()
endforeach()
if(_cds_broken)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)
  foreach(_t IN LISTS _cds_broken)
    message(STATUS "cds_reach_msgs: mending include folders of ${_t}")
    set_target_properties(${_t} PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
  endforeach()
endif()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
