# ROS 2 parameters of hand_ds (--ros-args --params-file config/hand_ds.yaml); see src/nodes/ds_node/params.rs.
hand_ds:
  ros__parameters:
    model: config/models/hand_ds.yaml
    alpha: 1.0            # speed gain of Algorithm 1
    beta: 1.0             # coupling gain of Algorithm 1
    tolerance: 0.1        # [rad] |xi| (9 joints, ~2 deg each) below which the hand DS is at its attractor
    rest_speed: 0.1       # [rad/s] ... and every measured finger within rest_speed x rest_time ...
    rest_time: 0.1        # [s] ... over the last rest_time: the hand is closed, the planner lifts
    control_rate_hz: 100.0
    input_timeout: 0.5    # [s] silence of an input after which the node holds
    use_sim_time: true
