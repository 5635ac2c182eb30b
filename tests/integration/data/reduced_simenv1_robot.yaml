# SIMENV1 reduced for CI (2.5 cm voxels, 160 x 120 camera), served by `vantage sim_robot` and
# driven by vantage_controller in two processes over DDS (tests/integration/controller_test.cpp).
# The controller reads no scene: its map's bounds are SIMENV1's, given here; sim_robot reads the
# scene. `vantage run` of this file is the in-process run the two-process one is compared with.
scene: ../../../config/scenes/simenv1.yaml
valuation: distance-to-cam
executor: stepped
seed: 3
map:
  voxel_size_m: 0.025   # 5 cm left the 4 cm table tops and legs path-dependent (docs/results.md)
  truncation_voxels: 2   # the full-size config's: the space under the table tops stays frontier
  bounds_min_m: [-1.0, -1.0, 0.0]
  bounds_max_m: [1.0, 1.0, 2.0]
camera: {width_px: 160, height_px: 120, fx_px: 131.25, fy_px: 131.25, cx_px: 79.5, cy_px: 59.5}
timing: {mode: modeled, modeled_update_s: 0.02}
limits: {max_virtual_time_s: 2000}
output: {metrics_every_iterations: 20}
robot_io:
  use_sim_time: true   # the clock topic of sim_robot, which runs faster than real time
