# ROS 2 parameters of icub_sim, every one at its default:
#   icub_sim --ros-args --params-file config/icub_sim.yaml
# Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this
# file (a test fails when the two differ). Your own overrides go in your own file, given after it:
#   icub_sim --ros-args --params-file config/icub_sim.yaml --params-file my_icub_sim.yaml
icub_sim:
  ros__parameters:
    # scene file (relative to the repository or absolute)
    scene: config/scenes/default.yaml
    # robot URDF (the single truth)
    urdf: urdf/icub.urdf
    # sim seconds per wall second, 0.01 to 100; <= 0 runs as fast as possible (live)
    real_time_factor: 1.0
    # physics step [s] (MuJoCo's default)
    timestep: 0.002
    # joint state rate [Hz, sim time]
    joint_state_rate_hz: 100.0
    # camera rate [Hz, sim time]
    camera_rate_hz: 30.0
    # /clock rate [Hz, sim time]
    clock_rate_hz: 200.0
    # ground truth rate [Hz, sim time]
    ground_truth_rate_hz: 30.0
    # render and publish the eye cameras
    cameras: true
    # publish /robot_description and /tf_static (latched) and /tf with every joint state, from the urdf
    publish_tf: true
    # also publish each camera's image_raw/compressed (image_transport's format), encoded off the step thread
    compressed_images: true
    # png (lossless) | jpeg
    compressed_format: png
    # JPEG quality of compressed_format: jpeg
    jpeg_quality: 90
    # camera width [px]
    image_width: 320
    # camera height [px]
    image_height: 240
    # camera vertical field of view [deg]
    fovy_deg: 50.0
    # camera images: raycast (CPU) or opengl (feature `opengl`, EGL device)
    renderer: raycast
    # stop after this much sim time [s]; 0 = run until stopped
    max_duration: 0.0
    # after each joint state, wait for a command (or lock_step_timeout) before simulating on
    lock_step: false
    # longest wait for a controller in lock-step [s, wall]
    lock_step_timeout: 0.5
    perturbation:
      # the object a perturbation set here moves (live)
      object: target
      # palm-to-object horizontal distance that fires a perturbation set here [m] (live)
      trigger_distance: 0.12
      # [dx, dy, dz]: arms a perturbation (replacing the scene's) that fires once [m]; [] = the scene's (live)
      displacement: []
    # refuse perturbations that would move an object off the table top (false: anywhere; MuJoCo may diverge)
    bound_perturbations: true
