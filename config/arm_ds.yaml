# ROS 2 parameters of arm_ds, every one at its default:
#   arm_ds --ros-args --params-file config/arm_ds.yaml
# Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this
# file (a test fails when the two differ). Your own overrides go in your own file, given after it:
#   arm_ds --ros-args --params-file config/arm_ds.yaml --params-file my_arm_ds.yaml
arm_ds:
  ros__parameters:
    # the DS model file (config/models/, docs/model_format.md)
    model: config/models/arm_ds.yaml
    # speed gain α of Algorithm 1
    alpha: 1.0
    # coupling gain β of Algorithm 1
    beta: 1.0
    # |ξ| below which the DS is at its attractor
    tolerance: 0.003
    # control rate on the node's clock [Hz]
    control_rate_hz: 100.0
    # silence of an input after which the node holds [s, wall]
    input_timeout: 0.5
    # IK rest posture: `start` (the reach's first posture) or `home`
    rest_posture: start
    # rest-posture model P(x, q) file (seed 002 §3.3, `train models`); empty: none
    posture_model: config/models/rest_posture.yaml
    # largest change of the palm's commanded velocity ξ̇a per second [m/s²]; 0: none (Algorithm 1 as written)
    max_acceleration: 1.0
    # the simulator's /clock
    use_sim_time: true
