/**:
  ros__parameters:
    use_sim_time: true
    alpha: 1
    fovy_deg: 50.0
/icub_sim:
  ros__parameters:
    real_time_factor: 0.0
    scene: config/scenes/human_obs5.yaml
    image_width: 64
"*_ds":
  ros__parameters:
    hand_orientation: []
    input_timeout: 0.5
