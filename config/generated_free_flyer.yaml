# Map completion of a generated multi-room scene (issue 17; `vantage scene generate`) with the
# free-flying camera: the apartment's 2 cm map, view selection and start carve, a 160 x 120
# camera (the same field of view) and modeled update times (deterministic, and each run takes
# about a minute), the camera moving 5 cm per mapping iteration. The scene is set per run:
#   vantage run config/generated_free_flyer.yaml --set scene=scenes/generated/rooms4_seed1.yaml
# config/experiments/generated.yaml runs ten of them with both selections.
scene: scenes/generated/rooms4_seed1.yaml
robot: free_flyer
robot_radius_m: 0.1
valuation: distance-to-cam
executor: stepped
seed: 1
initial_free_cube_m: 0.6
map:
  voxel_size_m: 0.02
  truncation_voxels: 2
camera:
  width_px: 160
  height_px: 120
  fx_px: 131.25
  fy_px: 131.25
  cx_px: 79.5
  cy_px: 59.5
  min_range_m: 0.5
  max_range_m: 4.0
view_selection:
  target_min_spacing_m: 0.15
  standoffs_m: [0.6, 1.0, 1.4]
  tilts_rad: [0.0, 0.6, 1.1]
  max_selections_per_bin: 2
timing:
  t_map_s: 0.2
  d_map_me: 0.05
  plan_queue_k: 2
  mode: modeled
  modeled_update_s: 0.02
limits:
  max_virtual_time_s: 20000
output:
  metrics_every_iterations: 10
telemetry:
  enabled: false
