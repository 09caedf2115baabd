# Mend for the ROS 2 Jazzy wheels on PyPI: their exported
# *__rosidl_generator_py targets name include folders of the machine the wheels
# were built on. Only where such a folder does not exist are the include folders
# reset to this machine's Python and NumPy; a normal ROS install is untouched.
# Call after find_package of the dependencies named.
macro(cds_reach_mend_pypi_wheels)
  set(_cds_broken "")
  foreach(_dep ${ARGN})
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
      message(STATUS "${PROJECT_NAME}: mending include folders of ${_t}")
      set_target_properties(${_t} PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
    endforeach()
  endif()
endmacro()
