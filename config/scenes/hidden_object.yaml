# A scene pair of paper fig. 1 with SIMENV0 as the background: on the orange table, a screen and,
# behind it, a small box that the start view cannot see; change detection finds the screen first
# and the box only once a view passes behind the screen. Both are `moved` (two separate groups).
name: hidden_object
bounds_m: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 2.0]}   # mapped volume; world frame, z up
room:                                  # walls on the bounds, seen from inside
  center_m: [0.0, 0.0, 1.0]
  size_m: [2.0, 2.0, 2.0]
  wall_color: [0.85, 0.62, 0.70]
  floor_color: [0.75, 0.55, 0.62]
  ceiling_color: [0.95, 0.80, 0.85]
objects:
  - {name: table_yellow_top, shape: box, size_m: [0.9, 0.6, 0.04], position_m: [0.35, 0.3, 0.72], color: [0.95, 0.85, 0.10]}
  - {name: table_yellow_leg1, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [-0.05, 0.05, 0.35], color: [0.95, 0.85, 0.10]}
  - {name: table_yellow_leg2, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [-0.05, 0.55, 0.35], color: [0.95, 0.85, 0.10]}
  - {name: table_yellow_leg3, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [0.75, 0.05, 0.35], color: [0.95, 0.85, 0.10]}
  - {name: table_yellow_leg4, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [0.75, 0.55, 0.35], color: [0.95, 0.85, 0.10]}
  - {name: table_orange_top, shape: box, size_m: [0.6, 0.9, 0.04], position_m: [-0.5, -0.25, 0.62], color: [0.95, 0.50, 0.10]}
  - {name: table_orange_leg1, shape: box, size_m: [0.04, 0.04, 0.6], position_m: [-0.75, -0.65, 0.3], color: [0.95, 0.50, 0.10]}
  - {name: table_orange_leg2, shape: box, size_m: [0.04, 0.04, 0.6], position_m: [-0.75, 0.15, 0.3], color: [0.95, 0.50, 0.10]}
  - {name: table_orange_leg3, shape: box, size_m: [0.04, 0.04, 0.6], position_m: [-0.25, -0.65, 0.3], color: [0.95, 0.50, 0.10]}
  - {name: table_orange_leg4, shape: box, size_m: [0.04, 0.04, 0.6], position_m: [-0.25, 0.15, 0.3], color: [0.95, 0.50, 0.10]}
  - {name: screen, shape: box, size_m: [0.3, 0.04, 0.25], position_m: [-0.5, -0.1, 0.765], color: [0.20, 0.45, 0.80], moved: true}
  - {name: hidden_box, shape: box, size_m: [0.08, 0.08, 0.08], position_m: [-0.5, 0.05, 0.68], color: [0.85, 0.20, 0.20], moved: true}
start_pose: {position_m: [0.0, -0.6, 1.2], rpy_rad: [0.0, 0.3, 1.5708]}   # looks along +y, 0.3 rad down
