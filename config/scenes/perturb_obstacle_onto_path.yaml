# Scene of icub_sim (format: src/sim/scene.rs). Root frame: x backward, y right, z up [m].
# human_obs8 whose obstacle, untagged (out of the way), jumps 8 cm onto the hand-target line
# when the palm comes near it; Human-study scene, obstacle position obs8 (17 cm from the table edge;
# the hand-target line is at 9 cm). Hand start y = 0.22, obstacle y = 0.095, target y = -0.005.
name: perturb_obstacle_onto_path
table: { center: [-0.36, 0.0, -0.11], half_size: [0.20, 0.40, 0.01], rgba: [0.55, 0.45, 0.35, 1] }
objects:
  - { name: target, role: target, shape: champagne_glass, xy: [-0.250, -0.005], rgba: [0.9, 0.08, 0.08, 1] }
  - { name: obstacle, role: obstacle, shape: champagne_glass, xy: [-0.330, 0.095], rgba: [0.1, 0.8, 0.1, 1] }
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
# Half the robot hand's 5 cm: the people's table at 0.5 scale (forward_planner margin).
planner_margin: 0.025
# The hand starts 14.8 cm from the obstacle's axis and passes it at 8 cm: it jumps on the way.
perturbation: { object: obstacle, trigger_distance: [0.10, 0.13], displacement: [0.08, 0.0, 0.0], seed: 5 }
