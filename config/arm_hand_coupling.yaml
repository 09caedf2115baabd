# ROS 2 parameters of arm_hand_coupling, every one at its default:
#   arm_hand_coupling --ros-args --params-file config/arm_hand_coupling.yaml
# Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this
# file (a test fails when the two differ). Your own overrides go in your own file, given after it:
#   arm_hand_coupling --ros-args --params-file config/arm_hand_coupling.yaml --params-file my_arm_hand_coupling.yaml
arm_hand_coupling:
  ros__parameters:
    # the coupling model file (config/models/)
    model: config/models/arm_hand_coupling.yaml
