# Scene of icub_sim (format: src/sim/scene.rs). Root frame: x backward, y right, z up [m].
# Random target: uniform in a 15 cm cube around the default target position (seed 002
# section 4.2; only x, y vary since the glass stands on the table), fixed obstacle. A target
# drawn within 12 cm of the obstacle's axis is drawn again: the grasping hand and forearm
# reach up to 10 cm from the target's axis on the hand's side (palm 5 cm, forearm 10 cm, to
# +x and +y; measured in MuJoCo), so nearer than that plus the obstacle's 2 cm radius the
# hand has no room to close round the glass without touching the obstacle.
name: random
table: { center: [-0.36, 0.0, -0.11], half_size: [0.20, 0.40, 0.01], rgba: [0.55, 0.45, 0.35, 1] }
objects:
  - { name: target, role: target, shape: champagne_glass, xy: [-0.27, 0.0], rgba: [0.9, 0.08, 0.08, 1] }
  - { name: obstacle, role: obstacle, shape: champagne_glass, xy: [-0.25, 0.10], rgba: [0.1, 0.8, 0.1, 1] }
random_target: { center: [-0.30, 0.02, 0.0], side: 0.15, seed: 11, clearance: 0.12 }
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
