# ROS 2 parameters of eye_arm_coupling, every one at its default:
#   eye_arm_coupling --ros-args --params-file config/eye_arm_coupling.yaml
# Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this
# file (a test fails when the two differ). Your own overrides go in your own file, given after it:
#   eye_arm_coupling --ros-args --params-file config/eye_arm_coupling.yaml --params-file my_eye_arm_coupling.yaml
eye_arm_coupling:
  ros__parameters:
    # the coupling model file (config/models/)
    model: config/models/eye_arm_coupling.yaml
