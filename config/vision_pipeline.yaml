# Parameters of the vision_segmentation node core (cds_reach::vision::StereoPipelineConfig).
# Seed 002 §3.4: 320x240 camera images -> 150x150 log-polar, colour segmentation,
# morphology, biggest blob, triangulation, second cue every 4 cycles.
image_width: 320
image_height: 240
log_polar:
  rings: 150          # N_rho, log radius (columns)
  wedges: 150         # N_theta, angle (rows)
  max_radius_px: null # null = half the image diagonal (whole field of view)
morphology:
  open_radius: 1      # 3x3 square
  close_radius: 1
min_blob_area_px2: 20.0
fixation_threshold_px: 5.0      # seed 002: 5-pixel tolerance
max_ray_gap_m: 0.02
confidence_eccentricity_px: 60.0
verification:
  every_n_cycles: 4             # seed 002 §3.4: the second detector runs every 4 cycles
  min_fill: 0.3
  max_fill: 1.5
  min_concentration: 0.6
  stride: 2
classes:
  - label: target               # "wine glass": red
    chroma: { r: [0.55, 1.0], g: [0.0, 0.3] }
    min_brightness: 12
    known_size: { width_m: 0.06, height_m: 0.08 }
  - label: obstacle             # "champagne glass": green
    chroma: { r: [0.0, 0.3], g: [0.5, 1.0] }
    min_brightness: 12
    known_size: { width_m: 0.04, height_m: 0.16 }
