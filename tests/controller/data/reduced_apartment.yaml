# The apartment (issue 17) reduced for CI: 5 cm voxels, 160 x 120 camera, modeled timing
# (deterministic), global-tour, the camera moving 5 cm per mapping iteration (2.5 x SIMENV1's
# D_map: 2.5 x fewer iterations for the same path), ground truth every 100 iterations, the same
# start carve as the full run.
scene: ../../../config/scenes/apartment.yaml
valuation: global-tour
executor: stepped
seed: 3
initial_free_cube_m: 0.6
map: {voxel_size_m: 0.05}
camera: {width_px: 160, height_px: 120, fx_px: 131.25, fy_px: 131.25, cx_px: 79.5, cy_px: 59.5}
timing: {mode: modeled, modeled_update_s: 0.02, d_map_me: 0.05}
limits: {max_virtual_time_s: 20000}
output: {metrics_every_iterations: 100}
