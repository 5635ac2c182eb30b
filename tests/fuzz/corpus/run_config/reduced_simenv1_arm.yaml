# SIMENV1 with the WAM, reduced for CI: 5 cm voxels, 160 x 120 camera, modeled timing
# (deterministic), the camera moving 5 cm per iteration. Same robot, base and start as
# config/simenv1_arm.yaml.
scene: ../../../config/scenes/simenv1.yaml
robot: arm
robot_description: ../../../config/robots/wam7.urdf
robot_base_pose: {position_m: [0.3, -0.55, 0.746]}
robot_start_configuration: [1.5708, -0.3, 0.0, 1.8, 0.0, 0.8, 0.0]
arm: {initial_free_margin_m: 0.25, observable_batch: 200, ik_restarts: 8, plant: {step_s: 0.001}}
valuation: distance-to-cam
executor: stepped
seed: 3
map: {voxel_size_m: 0.05}
camera: {width_px: 160, height_px: 120, fx_px: 131.25, fy_px: 131.25, cx_px: 79.5, cy_px: 59.5}
view_selection: {path_planner: {method: rrt_connect}}
timing: {mode: modeled, modeled_update_s: 0.02, d_map_me: 0.05}
limits: {max_virtual_time_s: 1500}
output: {metrics_every_iterations: 20}
