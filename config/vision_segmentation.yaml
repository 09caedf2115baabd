# ROS 2 parameters of vision_segmentation, every one at its default:
#   vision_segmentation --ros-args --params-file config/vision_segmentation.yaml
# Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this
# file (a test fails when the two differ). Your own overrides go in your own file, given after it:
#   vision_segmentation --ros-args --params-file config/vision_segmentation.yaml --params-file my_vision_segmentation.yaml
vision_segmentation:
  ros__parameters:
    # log-polar, morphology, thresholds
    pipeline_config: config/vision_pipeline.yaml
    # camera field of view until camera_info arrives [deg]
    fovy_deg: 50.0
    # raw: image_raw (sensor_msgs/Image); compressed: image_raw/compressed (PNG or JPEG, sensor_msgs/CompressedImage)
    image_transport: raw
    # noise added to every blob centroid, normal with this SD, for studies [px]; 0: none
    centroid_noise_px: 0.0
    # seed of the centroid noise
    noise_seed: 0
    # largest image–joint-state stamp gap [s]
    pose_tolerance: 0.05
    # silence after which every class is reported not seen [s]
    image_timeout: 1.0
    target:
      # target: normalised r range
      chroma_r: [0.55, 1.0]
      # target: normalised g range
      chroma_g: [0.0, 0.3]
      # target: least R+G+B/3
      min_brightness: 12.0
      # target: width for the size cue [m]
      width_m: 0.04
      # target: height for the size cue [m]
      height_m: 0.12
    obstacle:
      # obstacle: normalised r range
      chroma_r: [0.0, 0.3]
      # obstacle: normalised g range
      chroma_g: [0.5, 1.0]
      # obstacle: least R+G+B/3
      min_brightness: 12.0
      # obstacle: width for the size cue [m]
      width_m: 0.04
      # obstacle: height for the size cue [m]
      height_m: 0.12
    # the simulator's /clock
    use_sim_time: true
