# Parameters of vision_segmentation (ROS 2 parameter file):
#   vision_segmentation --ros-args --params-file config/vision_segmentation.yaml
# Colours are boxes in normalised rg chromaticity (r = R/(R+G+B), g = G/(R+G+B)), which
# shading leaves unchanged; sizes feed the second (size) cue.
vision_segmentation:
  ros__parameters:
    pipeline_config: config/vision_pipeline.yaml
    fovy_deg: 50.0            # until camera_info arrives
    image_transport: raw      # raw (image_raw) | compressed (image_raw/compressed, PNG)
    pose_tolerance: 0.05      # [s] image vs joint state stamp
    image_timeout: 1.0        # [s]
    target:                   # red champagne glass (the paper's iCub target, Fig. 12)
      chroma_r: [0.55, 1.0]
      chroma_g: [0.0, 0.3]
      min_brightness: 12.0
      width_m: 0.04
      height_m: 0.12
    obstacle:                 # green champagne glass
      chroma_r: [0.0, 0.3]
      chroma_g: [0.5, 1.0]
      min_brightness: 12.0
      width_m: 0.04
      height_m: 0.12
