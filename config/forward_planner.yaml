# ROS 2 parameters of forward_planner (--ros-args --params-file config/forward_planner.yaml);
# see src/nodes/forward_planner/params.rs. Seed 002 §3.2 end, §3.3.
forward_planner:
  ros__parameters:
    margin: 0.05             # [m] cylinder expansion (the robot hand); human-study scenes: 0.025
    safety_distance: 0.071   # [m] palm centre to obstacle centre along x (0.142 m human x 0.5)
    pass_height: 0.04        # [m] via point above the obstacle's top: the forearm, level with the obstacle, passes over it
    tie_band: 0.005          # [m] obstacle on the line: passed anterior
    target_label: target
    grasp_offset: [0.035, 0.040, -0.005]  # [m] palm goal − target centre: beside the flute
    grasp_orientation: [0.2088, -0.0609, 0.7089, -0.6709]  # palm frame of that grasp [w,x,y,z]
    grasp_azimuths_deg: [0.0, -10.0, 10.0, -20.0, -30.0, -40.0, -50.0, -60.0, -70.0, -80.0, -90.0]  # sides to grasp from, in order of preference
    arm_clearance: 0.04      # [m] the arm's least distance from the other objects wanted in the grasp posture
    way_clearance: 0.015     # [m] ... on the way down from a via point (nearer: by the approach point)
    max_orientation_error_deg: 8.0  # the grasp posture's largest miss of the hand orientation
    lift_height: 0.05
    switch_distance: 0.012
    lift_distance: 0.03      # [m] the closed hand lifts with the palm this near the grasp pose (the closing fingers push it off)
    replan_distance: 0.01
    hold_distance: 0.12      # [m] objects this near the palm keep their position (occlusion) ...
    jump_distance: 0.035     # [m] ... unless the estimate jumps this far along the table in one cycle (a perturbation)
    grasp_distance: 0.06     # [m] ... but this near the hand hides the object: kept whatever vision says
    target_timeout: 3.0      # [s] the target unseen this long (never, or lost far from the hand) stops the reach
    unreachable_timeout: 0.5 # [s] the target out of the arm's reach this long stops the reach
    segment_resend_period: 0.5 # [s] the current segment sent again this long after its last sending (latched delivery to a late reader is not reliable)
    silhouette_offset: -0.005 # [m] vision's point above the volume centre (measured: 5 mm below for the champagne glass)
    target_size: [0.02, 0.12]  # champagne glass
    obstacle_size: [0.02, 0.12]
    gaze_model: config/models/gaze_ds.yaml
    eye_arm_model: config/models/eye_arm_coupling.yaml
    arm_model: config/models/arm_ds.yaml
    hand_configurations: ''  # a file of passing and grasp hands (config/models/hand_configurations.yaml) in place of hand_preshape/hand_grasp
    rate_hz: 50.0
    use_sim_time: true
