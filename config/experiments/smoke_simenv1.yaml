# SIMENV1 reduced for the smoke suite (CI): 5 cm voxels, 160 x 120 camera with the Kinect's
# field of view, D_map of 4 cm per mapping iteration (twice the full configs', so half the
# iterations), ground truth every 25 iterations, and modeled update times, so that a run is
# bit-for-bit repeatable and its virtual runtime does not depend on the machine.
# Every key is documented in docs/config.md.
scene: ../scenes/simenv1.yaml
robot: free_flyer
valuation: distance-to-cam
executor: stepped
seed: 1
map: {voxel_size_m: 0.05}
camera: {width_px: 160, height_px: 120, fx_px: 131.25, fy_px: 131.25, cx_px: 79.5, cy_px: 59.5}
timing: {d_map_me: 0.04, mode: modeled, modeled_update_s: 0.02}
limits: {max_virtual_time_s: 2000}
output: {metrics_every_iterations: 25}
