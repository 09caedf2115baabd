# ROS 2 parameters of gaze_ds (--ros-args --params-file config/gaze_ds.yaml); see src/nodes/ds_node/params.rs.
gaze_ds:
  ros__parameters:
    model: config/models/gaze_ds.yaml
    alpha: 1.0            # speed gain of Algorithm 1
    beta: 1.0             # coupling gain of Algorithm 1
    tolerance: 2.0        # |xi| below which the DS is at its attractor
    control_rate_hz: 100.0
    input_timeout: 0.5    # [s] silence of an input after which the node holds
    use_sim_time: true
