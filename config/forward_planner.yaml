# ROS 2 parameters of forward_planner, every one at its default:
#   forward_planner --ros-args --params-file config/forward_planner.yaml
# Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this
# file (a test fails when the two differ). Your own overrides go in your own file, given after it:
#   forward_planner --ros-args --params-file config/forward_planner.yaml --params-file my_forward_planner.yaml
forward_planner:
  ros__parameters:
    # cylinder expansion in radius and height (the hand around the palm point) [m]; the human-study scenes: 0.025
    margin: 0.05
    # via point: palm centre to obstacle centre along x, d_safety [m] (people's 0.142 m x 0.5)
    safety_distance: 0.071
    # via point height above the obstacle's top (the forearm passes over it) [m]
    pass_height: 0.04
    # |obstacle x − path x| counted as on the line (passed anterior) [m]
    tie_band: 0.005
    # tag the objects in the reach's way and pass them by via points; false: none is tagged, the palm goes straight to the grasp (seed 002 footnote 4)
    avoid_obstacles: true
    # the object to grasp (never tagged)
    target_label: target
    # palm goal minus the target's volume centre, grasped from its preferred side (palm to -y, fingers to -x) [m]
    grasp_offset: [0.035, 0.04, -0.005]
    # palm frame of the grasp from its preferred side, quaternion [w, x, y, z] in root_link
    grasp_orientation: [0.2088, -0.0609, 0.7089, -0.6709]
    # sides to grasp from, turned about the target's vertical axis, in order of preference [deg]
    grasp_azimuths_deg: [0.0, -10.0, 10.0, -20.0, -30.0, -40.0, -50.0, -60.0, -70.0, -80.0, -90.0]
    # least distance of the arm's collision shapes from the other objects wanted in the grasp posture [m]
    arm_clearance: 0.04
    # least arm distance from the other objects wanted on the way down from a via point; nearer: by the approach point [m]
    way_clearance: 0.015
    # largest miss of the grasp's hand orientation by the grasp posture [deg]
    max_orientation_error_deg: 16.0
    # how far the palm lifts after the grasp [m]
    lift_height: 0.05
    # a via segment ends within this distance of the via point [m]
    switch_distance: 0.012
    # the closed hand lifts with the palm this near the grasp pose [m]
    lift_distance: 0.03
    # an object estimate that moves this far re-plans [m]
    replan_distance: 0.01
    # a file of hand configurations of passing an obstacle and of the grasp (train models writes config/models/hand_configurations.yaml) in place of hand_preshape and hand_grasp; '' (default): those
    hand_configurations: ''
    # hand configuration to pass an obstacle, without a hand_configurations file or with one without it [rad]
    hand_preshape: [0.0, 0.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    # hand configuration of the grasp, without a hand_configurations file [rad]
    hand_grasp: [0.06, 0.89, 0.75, 0.19, 0.22, 0.79, 1.24, 1.04, 0.71]
    # objects this near the palm keep their position ... [m]
    hold_distance: 0.12
    # ... unless their estimate jumps this far along the table (x, y) in one cycle [m]
    jump_distance: 0.035
    # objects this near the palm keep their position even when they jump [m]
    grasp_distance: 0.06
    # the target unseen this long (never, or lost far from the hand) stops the reach [s]
    target_timeout: 3.0
    # the target out of the arm's reach this long stops the reach [s]
    unreachable_timeout: 0.5
    # the current segment is sent again this long after the last sending (a late reader's copy) [s]
    segment_resend_period: 0.5
    # vision's point lies this far above the volume centre [m] (champagne glass: 5 mm below)
    silhouette_offset: -0.005
    # target cylinder radius, height [m]
    target_size: [0.02, 0.12]
    # obstacle cylinder radius, height [m]
    obstacle_size: [0.02, 0.12]
    # gaze DS of the forward model
    gaze_model: config/models/gaze_ds.yaml
    # eye→arm coupling of the forward model
    eye_arm_model: config/models/eye_arm_coupling.yaml
    # arm DS of the forward model
    arm_model: config/models/arm_ds.yaml
    # planning rate [Hz]
    rate_hz: 50.0
    # the simulator's /clock
    use_sim_time: true
