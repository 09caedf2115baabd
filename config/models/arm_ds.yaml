format: cds_reach.gmm_model
version: 1
kind: dynamics
name: arm_ds
state:
  description: linear starter DS xi_dot = -2 xi
  input:
    names:
    - xi1
    - xi2
    - xi3
    unit: m
  output:
    names:
    - dxi1
    - dxi2
    - dxi3
    unit: m/s
attractor:
- 0.0
- 0.0
- 0.0
gmm:
  priors:
  - 1.0
  means:
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
  covariances:
  - - - 0.010000000000000002
      - 0.0
      - 0.0
      - -0.020000000000000004
      - 0.0
      - 0.0
    - - 0.0
      - 0.010000000000000002
      - 0.0
      - 0.0
      - -0.020000000000000004
      - 0.0
    - - 0.0
      - 0.0
      - 0.010000000000000002
      - 0.0
      - 0.0
      - -0.020000000000000004
    - - -0.020000000000000004
      - 0.0
      - 0.0
      - 0.040400000000000005
      - 0.0
      - 0.0
    - - 0.0
      - -0.020000000000000004
      - 0.0
      - 0.0
      - 0.040400000000000005
      - 0.0
    - - 0.0
      - 0.0
      - -0.020000000000000004
      - 0.0
      - 0.0
      - 0.040400000000000005
training:
  data_hash: ''
  data_source: hand-written starter model (no demonstrations)
  n_demos: 0
  n_points: 0
  k: 1
  objective: mse
  cv_scores: []
  stability_margin: 4.0
  train_seconds: 0.0
  tool: cds_reach 0.1.0 (starter model)
