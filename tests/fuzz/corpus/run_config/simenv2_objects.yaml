# Active object segmentation in SIMENV2 with the free-flying camera (paper §7.3): change detection
# against a background map of SIMENV0 (the same room without the four objects), object models,
# and view selection that finishes what changed first (valuation: combined-chdet-camdist, eq. 5).
# Make the background first, then run:
#   vantage run config/simenv0_free_flyer.yaml --out results/simenv0
#   vantage run config/simenv2_objects.yaml
# Other scene pairs: --set scene=... --set object_modeling.background_map=.../map.vmap (a map of
# the same bounds and voxel size). Every key is documented in docs/config.md.
scene: scenes/simenv2.yaml
robot: free_flyer
robot_radius_m: 0.1
valuation: combined-chdet-camdist
executor: stepped
seed: 1
initial_free_cube_m: 0.4
map:
  voxel_size_m: 0.02
  truncation_voxels: 2   # 4 cm: the band behind a 4 cm table top ends at its underside, so the
                         # space below stays unseen (frontier) until a view from below measures it
camera:
  width_px: 640
  height_px: 480
  fx_px: 525.0
  fy_px: 525.0
  cx_px: 319.5
  cy_px: 239.5
  min_range_m: 0.5
  max_range_m: 4.0
object_modeling:
  background_map: ../results/simenv0/map.vmap   # relative to this file
  likely_changed_probability: 0.6               # paper: p(m) > 0.6
view_selection:
  target_min_spacing_m: 0.15   # 5 cm cells: about a third more view targets (docs/results.md)
  standoffs_m: [0.6, 1.0, 1.4]
  tilts_rad: [0.0, 0.6, 1.1]
  max_selections_per_bin: 2
  near_changed_distance_m: 0.03   # the §7.3 score: frontier within 3 cm of what changed
timing:
  t_map_s: 0.2
  d_map_me: 0.02
  plan_queue_k: 2
  mode: measured
limits:
  max_virtual_time_s: 3000
output:
  metrics_every_iterations: 5
telemetry:
  enabled: true        # DDS topics vantage/* (docs/telemetry.md); watch with `vantage telemetry`
  domain_id: 0
