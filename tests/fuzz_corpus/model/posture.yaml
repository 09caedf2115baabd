format: cds_reach.gmm_model
version: 1
kind: posture
name: rest_posture
state:
  description: 'fuzz seed: P(x, q), x the palm position [m], q torso pitch, torso yaw, shoulder abduction, shoulder flexion [rad]'
  input:
    names: [x, y, z]
    unit: m
  output:
    names: [torso_pitch, torso_yaw, r_shoulder_roll, r_shoulder_pitch]
    unit: rad
gmm:
  priors: [0.5, 0.5]
  means:
  - [-0.30, 0.10, 0.05, 0.10, 0.00, 0.40, -0.50]
  - [-0.25, 0.20, 0.10, 0.05, 0.20, 0.60, -0.30]
  covariances:
  - - [0.0025, 0, 0, 0, 0, 0, 0]
    - [0, 0.0025, 0, 0, 0, 0, 0]
    - [0, 0, 0.0025, 0, 0, 0, 0]
    - [0, 0, 0, 0.01, 0, 0, 0]
    - [0, 0, 0, 0, 0.01, 0, 0]
    - [0, 0, 0, 0, 0, 0.01, 0]
    - [0, 0, 0, 0, 0, 0, 0.01]
  - - [0.0025, 0, 0, 0, 0, 0, 0]
    - [0, 0.0025, 0, 0, 0, 0, 0]
    - [0, 0, 0.0025, 0, 0, 0, 0]
    - [0, 0, 0, 0.01, 0, 0, 0]
    - [0, 0, 0, 0, 0.01, 0, 0]
    - [0, 0, 0, 0, 0, 0.01, 0]
    - [0, 0, 0, 0, 0, 0, 0.01]
training:
  data_hash: ''
  data_source: hand-written fuzz seed
  n_demos: 0
  n_points: 0
  k: 2
  objective: em
  cv_scores: []
  stability_margin: null
  train_seconds: 0.0
  tool: cds_reach 0.1.0
