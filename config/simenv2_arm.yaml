# Map completion of SIMENV2 with the camera on the palm of a simulated 7-DOF WAM arm (paper §7.2,
# table 4): the base stands on a 0.4 m pedestal in front of the yellow table and does not move; the arm
# moves by joint-space interpolation (RRT-Connect where the straight path is blocked), Simbody
# integrates its dynamics under a computed-torque controller and the camera renders from the
# realized state, with the arm in view (mapping drops its pixels). Coverage is measured against
# what the arm's camera can observe. Every key is documented in docs/config.md.
scene: scenes/simenv2.yaml
robot: arm
robot_description: robots/wam7.urdf
robot_base_pose: {position_m: [0.3, -0.55, 0.746], rpy_rad: [0.0, 0.0, 0.0]}  # the shoulder; the pedestal stands on the floor
robot_start_configuration: [1.5708, -0.3, 0.0, 1.8, 0.0, 0.8, 0.0]   # camera 1.2 m up, looking along +y, 0.7 rad down
arm:
  sphere_padding_m: 0.01
  initial_free_margin_m: 0.25
  self_filter_margin_m: 0.03
  dynamics: true
valuation: distance-to-cam
executor: stepped
seed: 1
initial_free_cube_m: 0.4
map:
  voxel_size_m: 0.02
  truncation_voxels: 2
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
  target_min_spacing_m: 0.15
  standoffs_m: [0.6, 1.0, 1.4]
  tilts_rad: [0.0, 0.6, 1.1]
  max_selections_per_bin: 2
  return_to_start_when_stuck: true   # an arm can rest where no view can be planned to
  path_planner:
    method: rrt_connect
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
  enabled: true
  domain_id: 0
