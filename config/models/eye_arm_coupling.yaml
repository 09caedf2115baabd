format: cds_reach.gmm_model
version: 1
kind: coupling
name: eye_arm_coupling
state:
  description: 'starter coupling through the origin: slave = slope * |master|, slope [0.0, 0.0, 0.0]'
  input:
    names:
    - psi1
    unit: px
  output:
    names:
    - slave1
    - slave2
    - slave3
    unit: m
coupling:
  psi: norm
  master_dim: 2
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
      - 0.0
      - 0.0
    - - 0.0
      - 0.0025000000000000005
      - 0.0
      - 0.0
    - - 0.0
      - 0.0
      - 0.0025000000000000005
      - 0.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.0025000000000000005
training:
  data_hash: ''
  data_source: hand-written starter model (no demonstrations)
  n_demos: 0
  n_points: 0
  k: 1
  objective: em
  cv_scores: []
  stability_margin: null
  train_seconds: 0.0
  tool: cds_reach 0.1.0 (starter model)
