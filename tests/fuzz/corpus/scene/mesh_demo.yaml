# A user scene with mesh objects: an OBJ pyramid and a PLY prism on the yellow table.
name: mesh_demo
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
  - {name: pyramid, shape: mesh, file: meshes/pyramid.obj, scale: 1.0, position_m: [0.20, 0.30, 0.74], rpy_rad: [0.0, 0.0, 0.4], color: [0.60, 0.20, 0.70], moved: true}
  - {name: prism, shape: mesh, file: meshes/prism.ply, scale: 1.2, position_m: [0.55, 0.35, 0.74], color: [0.20, 0.60, 0.90], moved: true}
start_pose: {position_m: [0.0, -0.6, 1.2], rpy_rad: [0.0, 0.3, 1.5708]}   # looks along +y, 0.3 rad down
