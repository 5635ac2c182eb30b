# Map completion of the 10 x 10 x 3 m apartment (issue 17) with the free-flying camera: the same
# 2 cm map, camera and timing as SIMENV1 (config/simenv1_free_flyer.yaml), distance-to-cam view
# selection, stepped executor on virtual time. Every key is documented in docs/config.md.
scene: scenes/apartment.yaml
robot: free_flyer
robot_radius_m: 0.1
valuation: distance-to-cam
executor: stepped
seed: 1
initial_free_cube_m: 0.6   # at 0.4 the first view's cone is too thin near its apex for the 0.1 m ball to leave the cube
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
view_selection:
  target_min_spacing_m: 0.15   # 5 cm cells: about a third more view targets (docs/results.md)
  standoffs_m: [0.6, 1.0, 1.4]
  tilts_rad: [0.0, 0.6, 1.1]
  max_selections_per_bin: 2
timing:
  t_map_s: 0.2
  d_map_me: 0.02
  plan_queue_k: 2
  mode: measured
limits:
  max_virtual_time_s: 20000
output:
  metrics_every_iterations: 10   # a run of ~20000 iterations: the series keeps 2000 points
telemetry:
  enabled: false       # DDS topics vantage/* (docs/telemetry.md); watch with `vantage telemetry`
  domain_id: 0
