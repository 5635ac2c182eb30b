# A small room with a black box that returns no depth (paper §8): its faces stay frontier, and
# the run must end by measurability instead of looping.
name: no_return
bounds_m: {min: [-0.8, -0.8, 0.0], max: [0.8, 0.8, 1.6]}
room:
  center_m: [0.0, 0.0, 0.8]
  size_m: [1.6, 1.6, 1.6]
  wall_color: [0.85, 0.62, 0.70]
  floor_color: [0.75, 0.55, 0.62]
  ceiling_color: [0.95, 0.80, 0.85]
objects:
  - {name: black_box, shape: box, size_m: [0.3, 0.3, 0.3], position_m: [0.3, 0.3, 0.15], color: [0.02, 0.02, 0.02], returns_depth: false}
start_pose: {position_m: [-0.3, -0.3, 0.9], rpy_rad: [0.0, 0.3, 0.785]}
