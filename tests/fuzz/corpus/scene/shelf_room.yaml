# A user scene that is harder than SIMENV0-2 (issue 5): a bigger room (3 x 2.4 m, 2.2 m high), a
# shelf against the +x wall whose three compartments open only 0.25 m high, a box inside one of
# them, a cabinet that hides a crate in the corner behind it, and two mesh objects.
# Boards and panels are 4 cm thick, like the tables' tops.
name: shelf_room
bounds_m: {min: [-1.5, -1.2, 0.0], max: [1.5, 1.2, 2.2]}   # mapped volume; world frame, z up
room:
  center_m: [0.0, 0.0, 1.1]
  size_m: [3.0, 2.4, 2.2]
  wall_color: [0.80, 0.78, 0.70]
  floor_color: [0.55, 0.45, 0.35]
  ceiling_color: [0.95, 0.95, 0.92]
objects:
  # Shelf: x 1.15..1.5 (its back is the wall), y -0.5..0.5, boards at z 0.02, 0.31, 0.60, 0.89.
  - {name: shelf_side_left, shape: box, size_m: [0.35, 0.04, 0.91], position_m: [1.325, -0.52, 0.455], color: [0.55, 0.35, 0.20]}
  - {name: shelf_side_right, shape: box, size_m: [0.35, 0.04, 0.91], position_m: [1.325, 0.52, 0.455], color: [0.55, 0.35, 0.20]}
  - {name: shelf_board_0, shape: box, size_m: [0.35, 1.0, 0.04], position_m: [1.325, 0.0, 0.02], color: [0.60, 0.40, 0.22]}
  - {name: shelf_board_1, shape: box, size_m: [0.35, 1.0, 0.04], position_m: [1.325, 0.0, 0.31], color: [0.60, 0.40, 0.22]}
  - {name: shelf_board_2, shape: box, size_m: [0.35, 1.0, 0.04], position_m: [1.325, 0.0, 0.60], color: [0.60, 0.40, 0.22]}
  - {name: shelf_board_3, shape: box, size_m: [0.35, 1.0, 0.04], position_m: [1.325, 0.0, 0.89], color: [0.60, 0.40, 0.22]}
  - {name: shelf_box, shape: box, size_m: [0.2, 0.3, 0.15], position_m: [1.3, -0.2, 0.405], color: [0.20, 0.55, 0.30], moved: true}
  # Cabinet near the -x/+y corner, and the crate it hides from the middle of the room.
  - {name: cabinet, shape: box, size_m: [0.4, 0.5, 1.1], position_m: [-0.8, 0.55, 0.55], color: [0.35, 0.35, 0.45]}
  - {name: crate, shape: box, size_m: [0.25, 0.25, 0.25], position_m: [-1.2, 0.95, 0.125], color: [0.80, 0.60, 0.20], moved: true}
  # Mesh objects: a pyramid on the cabinet, a prism on the floor.
  - {name: pyramid, shape: mesh, file: meshes/pyramid.obj, scale: 1.5, position_m: [-0.8, 0.55, 1.1], color: [0.60, 0.20, 0.70], moved: true}
  - {name: prism, shape: mesh, file: meshes/prism.ply, scale: 1.5, position_m: [0.2, -0.6, 0.0], color: [0.20, 0.60, 0.90], moved: true}
start_pose: {position_m: [0.0, 0.0, 1.2], rpy_rad: [0.0, 0.3, 0.0]}   # looks along +x, 0.3 rad down
