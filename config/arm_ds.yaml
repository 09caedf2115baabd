# ROS 2 parameters of arm_ds (--ros-args --params-file config/arm_ds.yaml); see src/nodes/ds_node/params.rs.
arm_ds:
  ros__parameters:
    model: config/models/arm_ds.yaml
    alpha: 1.0            # speed gain of Algorithm 1
    beta: 1.0             # coupling gain of Algorithm 1
    tolerance: 0.003        # |xi| below which the DS is at its attractor
    control_rate_hz: 100.0
    input_timeout: 0.5    # [s] silence of an input after which the node holds
    rest_posture: start   # IK rest posture: start (the reach's first posture) or home
    posture_model: ''     # rest-posture model P(x, q) file from `cds_reach train models` ('' = none)
    hand_orientation: [0.2088, -0.0609, 0.7089, -0.6709]  # palm frame of the grasp, [w,x,y,z]; [] = free
    use_sim_time: true
