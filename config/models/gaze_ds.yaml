format: cds_reach.gmm_model
version: 1
kind: dynamics
name: gaze_ds
state:
  description: linear starter DS xi_dot = -6 xi
  input:
    names:
    - xi1
    - xi2
    unit: px
  output:
    names:
    - dxi1
    - dxi2
    unit: px/s
attractor:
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
  covariances:
  - - - 3600.0
      - 0.0
      - -21600.0
      - 0.0
    - - 0.0
      - 3600.0
      - 0.0
      - -21600.0
    - - -21600.0
      - 0.0
      - 130896.0
      - 0.0
    - - 0.0
      - -21600.0
      - 0.0
      - 130896.0
training:
  data_hash: ''
  data_source: hand-written starter model (no demonstrations)
  n_demos: 0
  n_points: 0
  k: 1
  objective: mse
  cv_scores: []
  stability_margin: 12.0
  train_seconds: 0.0
  tool: cds_reach 0.1.0 (starter model)
