# Scene of icub_sim (format: src/sim/scene.rs). Root frame: x backward, y right, z up [m].
# The target is lost on the way: when the palm comes within 15 cm of it, it jumps 37 cm to the
# robot's left, to the table's edge, out of both cameras' view (issue 9, bad input: the planner
# stops the reach after its target_timeout; the gaze holds, the arm stops, the hand keeps its
# posture).
name: perturb_target_out_of_view
table: { center: [-0.36, 0.0, -0.11], half_size: [0.20, 0.40, 0.01], rgba: [0.55, 0.45, 0.35, 1] }
objects:
  - { name: target, role: target, shape: champagne_glass, xy: [-0.250, -0.005], rgba: [0.9, 0.08, 0.08, 1] }
posture:
  torso_pitch: -0.0634
  torso_roll: 0.0437
  torso_yaw: 0.1385
  r_shoulder_pitch: -0.3750
  r_shoulder_roll: 0.4395
  r_shoulder_yaw: 0.0356
  r_elbow: 0.7628
  r_wrist_prosup: 0.0000
  r_wrist_pitch: 0.0416
  r_wrist_yaw: 0.0001
  neck_pitch: -0.55
  eyes_tilt: -0.35
perturbation: { object: target, trigger_distance: [0.15, 0.15], displacement: [0.0, -0.37, 0.0], seed: 3 }
