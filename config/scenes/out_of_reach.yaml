# Scene of icub_sim (format: src/sim/scene.rs). Root frame: x backward, y right, z up [m].
# The target stands near the table's far right corner, wholly in view but out of the right arm's
# reach (its grasp pose ~10 cm beyond it): issue 9, bad input, the planner refuses it with the
# distance by which it is out of reach and stops the reach. (Until 2026-12-24 it stood in the
# corner itself, [-0.50, 0.35], partly out of view at the start: vision's first estimates jumped
# by up to 7 cm, 1.7–7.9 cm out of reach, and one run in a few reached for an estimate in reach;
# that failure is out of view, not out of reach, and stays open in issue 28.)
name: out_of_reach
table: { center: [-0.36, 0.0, -0.11], half_size: [0.20, 0.40, 0.01], rgba: [0.55, 0.45, 0.35, 1] }
objects:
  - { name: target, role: target, shape: champagne_glass, xy: [-0.55, 0.30], rgba: [0.9, 0.08, 0.08, 1] }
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
