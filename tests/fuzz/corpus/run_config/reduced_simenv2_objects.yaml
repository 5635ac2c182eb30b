# SIMENV2 with object modeling, reduced for CI (as reduced_simenv1.yaml); the tests give the
# background map (a reduced SIMENV0 run's map.vmap) with --set object_modeling.background_map=.
scene: ../../../config/scenes/simenv2.yaml
valuation: distance-to-cam
executor: stepped
seed: 3
map: {voxel_size_m: 0.04}   # every 4 cm table leg holds voxel centres (not so at 5 cm)
camera: {width_px: 160, height_px: 120, fx_px: 131.25, fy_px: 131.25, cx_px: 79.5, cy_px: 59.5}
object_modeling: {pixel_stride: 1, min_object_area_m2: 0.005}   # specks of a few 4 cm triangles
timing: {mode: modeled, modeled_update_s: 0.02}
limits: {max_virtual_time_s: 2000}
output: {metrics_every_iterations: 20}
