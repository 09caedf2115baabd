# ROS 2 parameters of hand_ds, every one at its default:
#   hand_ds --ros-args --params-file config/hand_ds.yaml
# Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this
# file (a test fails when the two differ). Your own overrides go in your own file, given after it:
#   hand_ds --ros-args --params-file config/hand_ds.yaml --params-file my_hand_ds.yaml
hand_ds:
  ros__parameters:
    # the DS model file (config/models/, docs/model_format.md)
    model: config/models/hand_ds.yaml
    # speed gain α of Algorithm 1
    alpha: 1.0
    # coupling gain β of Algorithm 1
    beta: 1.0
    # |ξ| below which the DS is at its attractor
    tolerance: 0.1
    # control rate on the node's clock [Hz]
    control_rate_hz: 100.0
    # silence of an input after which the node holds [s, wall]
    input_timeout: 0.5
    # mean finger speed below which the grip has stopped moving: every finger within rest_speed × rest_time over rest_time [rad/s]
    rest_speed: 0.1
    # the window over which the fingers stay within rest_speed × rest_time before the lift [s]
    rest_time: 0.1
    # the simulator's /clock
    use_sim_time: true
