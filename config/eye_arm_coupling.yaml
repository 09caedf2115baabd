# ROS 2 parameters of eye_arm_coupling (--ros-args --params-file config/eye_arm_coupling.yaml).
eye_arm_coupling:
  ros__parameters:
    model: config/models/eye_arm_coupling.yaml
