# ROS 2 parameters of gaze_ds, every one at its default:
#   gaze_ds --ros-args --params-file config/gaze_ds.yaml
# Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this
# file (a test fails when the two differ). Your own overrides go in your own file, given after it:
#   gaze_ds --ros-args --params-file config/gaze_ds.yaml --params-file my_gaze_ds.yaml
gaze_ds:
  ros__parameters:
    # the DS model file (config/models/, docs/model_format.md)
    model: config/models/gaze_ds.yaml
    # speed gain α of Algorithm 1
    alpha: 1.0
    # coupling gain β of Algorithm 1
    beta: 1.0
    # |ξ| below which the DS is at its attractor
    tolerance: 2.0
    # control rate on the node's clock [Hz]
    control_rate_hz: 100.0
    # silence of an input after which the node holds [s, wall]
    input_timeout: 0.5
    # object fixated before the first segment
    initial_target: target
    # right camera field of view [deg]
    fovy_deg: 50.0
    # the simulator's /clock
    use_sim_time: true
