# Parameters of icub_sim (ROS 2 parameter file):
#   icub_sim --ros-args --params-file config/icub_sim.yaml
icub_sim:
  ros__parameters:
    scene: config/scenes/default.yaml
    urdf: urdf/icub.urdf
    real_time_factor: 1.0        # <= 0: as fast as possible
    timestep: 0.002              # [s] (MuJoCo's default; 0.001 costs twice the wall time)
    joint_state_rate_hz: 100.0   # sim time
    camera_rate_hz: 30.0         # sim time, both eyes
    clock_rate_hz: 200.0
    ground_truth_rate_hz: 30.0
    cameras: true
    compressed_images: true      # also /icub/cam/{left,right}/image_raw/compressed (a default rclpy subscriber gets them all)
    compressed_format: png       # png (lossless) | jpeg
    jpeg_quality: 90
    image_width: 320
    image_height: 240
    fovy_deg: 50.0
    renderer: raycast            # raycast (CPU) | opengl (build with --features opengl; needs EGL)
    max_duration: 0.0            # [s] of sim time; 0 = until stopped
    bound_perturbations: true    # refuse perturbations that leave the table top (MuJoCo resets on a huge one)
    perturbation:                # live: `ros2 param set /icub_sim perturbation.displacement "[0.0, -0.05, 0.0]"`
      object: target
      trigger_distance: 0.12     # [m] palm to the object's axis, horizontally
      displacement: []           # [dx, dy, dz] m arms a perturbation (replacing the scene's); [] = the scene's
