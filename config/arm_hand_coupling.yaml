# ROS 2 parameters of arm_hand_coupling (--ros-args --params-file config/arm_hand_coupling.yaml).
arm_hand_coupling:
  ros__parameters:
    model: config/models/arm_hand_coupling.yaml
