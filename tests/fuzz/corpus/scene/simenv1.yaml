# SIMENV1 (paper §7, fig. 4): two tables, one object.
# A 2 x 2 m room, 2 m high, pink walls/floor/ceiling; the yellow and the orange table stand in
# the same places in SIMENV0/1/2. Tables: 4 cm tops on 4 x 4 cm legs, the legs resting on the floor.
name: simenv1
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
  # the one object of SIMENV1, on the yellow table (differs from SIMENV0)
  - {name: can, shape: cylinder, radius_m: 0.06, height_m: 0.22, position_m: [0.35, 0.30, 0.85], color: [0.20, 0.40, 0.85], moved: true}
start_pose: {position_m: [0.0, -0.6, 1.2], rpy_rad: [0.0, 0.3, 1.5708]}   # looks along +y, 0.3 rad down
