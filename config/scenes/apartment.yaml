# A 10 x 10 x 3 m apartment (issue 17): four rooms joined by 0.9 m doorways under 2.1 m lintels,
# 10 cm interior walls, and furniture: tables, shelves with cubbies, a sofa, a bed, a counter,
# a wardrobe, objects on surfaces and two mesh objects. The living room (south-west) holds the
# start pose; the kitchen is north-west, the bedroom south-east, the study north-east.
# Written in the same format as every scene (docs/config.md); 40 x SIMENV1's volume.
name: apartment
bounds_m: {min: [-5.0, -5.0, 0.0], max: [5.0, 5.0, 3.0]}   # mapped volume; world frame, z up
room:                                  # outer walls on the bounds, seen from inside
  center_m: [0.0, 0.0, 1.5]
  size_m: [10.0, 10.0, 3.0]
  wall_color: [0.90, 0.88, 0.82]
  floor_color: [0.60, 0.48, 0.36]
  ceiling_color: [0.96, 0.96, 0.94]
objects:
  # Interior walls: x = 0 (west | east), y = 1.5 in the west half, y = 0 in the east half.
  - {name: wall_ns_1, shape: box, size_m: [0.1, 2.5, 3], position_m: [0, -3.75, 1.5], color: [0.90, 0.88, 0.82]}
  - {name: wall_ns_2, shape: box, size_m: [0.1, 3.6, 3], position_m: [0, 0.2, 1.5], color: [0.90, 0.88, 0.82]}
  - {name: wall_ns_3, shape: box, size_m: [0.1, 2.1, 3], position_m: [0, 3.95, 1.5], color: [0.90, 0.88, 0.82]}
  - {name: wall_ns_lintel_1, shape: box, size_m: [0.1, 0.9, 0.9], position_m: [0, -2.05, 2.55], color: [0.90, 0.88, 0.82]}
  - {name: wall_ns_lintel_2, shape: box, size_m: [0.1, 0.9, 0.9], position_m: [0, 2.45, 2.55], color: [0.90, 0.88, 0.82]}
  - {name: wall_west_1, shape: box, size_m: [2.4, 0.1, 3], position_m: [-3.8, 1.5, 1.5], color: [0.90, 0.88, 0.82]}
  - {name: wall_west_2, shape: box, size_m: [1.65, 0.1, 3], position_m: [-0.875, 1.5, 1.5], color: [0.90, 0.88, 0.82]}
  - {name: wall_west_lintel_1, shape: box, size_m: [0.9, 0.1, 0.9], position_m: [-2.15, 1.5, 2.55], color: [0.90, 0.88, 0.82]}
  - {name: wall_east_1, shape: box, size_m: [2.45, 0.1, 3], position_m: [1.275, 0, 1.5], color: [0.90, 0.88, 0.82]}
  - {name: wall_east_2, shape: box, size_m: [1.6, 0.1, 3], position_m: [4.2, 0, 1.5], color: [0.90, 0.88, 0.82]}
  - {name: wall_east_lintel_1, shape: box, size_m: [0.9, 0.1, 0.9], position_m: [2.95, 0, 2.55], color: [0.90, 0.88, 0.82]}
  # Living room (x -5..0, y -5..1.5): sofa against the south wall, coffee table, bookshelf.
  - {name: sofa_seat, shape: box, size_m: [2, 0.8, 0.45], position_m: [-2.5, -4.4, 0.225], color: [0.30, 0.42, 0.55]}
  - {name: sofa_back, shape: box, size_m: [2, 0.2, 0.9], position_m: [-2.5, -4.9, 0.45], color: [0.30, 0.42, 0.55]}
  - {name: sofa_arm_1, shape: box, size_m: [0.2, 0.8, 0.6], position_m: [-3.6, -4.4, 0.3], color: [0.30, 0.42, 0.55]}
  - {name: sofa_arm_2, shape: box, size_m: [0.2, 0.8, 0.6], position_m: [-1.4, -4.4, 0.3], color: [0.30, 0.42, 0.55]}
  - {name: coffee_table_top, shape: box, size_m: [1, 0.6, 0.04], position_m: [-2.5, -2.9, 0.4], color: [0.55, 0.36, 0.20]}
  - {name: coffee_table_leg1, shape: box, size_m: [0.04, 0.04, 0.38], position_m: [-2.95, -3.15, 0.19], color: [0.55, 0.36, 0.20]}
  - {name: coffee_table_leg2, shape: box, size_m: [0.04, 0.04, 0.38], position_m: [-2.95, -2.65, 0.19], color: [0.55, 0.36, 0.20]}
  - {name: coffee_table_leg3, shape: box, size_m: [0.04, 0.04, 0.38], position_m: [-2.05, -3.15, 0.19], color: [0.55, 0.36, 0.20]}
  - {name: coffee_table_leg4, shape: box, size_m: [0.04, 0.04, 0.38], position_m: [-2.05, -2.65, 0.19], color: [0.55, 0.36, 0.20]}
  - {name: mug, shape: cylinder, radius_m: 0.045, height_m: 0.1, position_m: [-2.7, -2.9, 0.47], color: [0.85, 0.20, 0.20], moved: true}
  - {name: bookshelf_side_1, shape: box, size_m: [0.35, 0.04, 1.8], position_m: [-4.825, -0.98, 0.9], color: [0.50, 0.32, 0.18]}
  - {name: bookshelf_side_2, shape: box, size_m: [0.35, 0.04, 1.8], position_m: [-4.825, 0.18, 0.9], color: [0.50, 0.32, 0.18]}
  - {name: bookshelf_divider, shape: box, size_m: [0.35, 0.04, 1.8], position_m: [-4.825, -0.4, 0.9], color: [0.50, 0.32, 0.18]}
  - {name: bookshelf_board_0, shape: box, size_m: [0.35, 1.2, 0.04], position_m: [-4.825, -0.4, 0.02], color: [0.50, 0.32, 0.18]}
  - {name: bookshelf_board_1, shape: box, size_m: [0.35, 1.2, 0.04], position_m: [-4.825, -0.4, 0.6], color: [0.50, 0.32, 0.18]}
  - {name: bookshelf_board_2, shape: box, size_m: [0.35, 1.2, 0.04], position_m: [-4.825, -0.4, 1.2], color: [0.50, 0.32, 0.18]}
  - {name: bookshelf_board_3, shape: box, size_m: [0.35, 1.2, 0.04], position_m: [-4.825, -0.4, 1.78], color: [0.50, 0.32, 0.18]}
  - {name: book_box, shape: box, size_m: [0.22, 0.3, 0.25], position_m: [-4.85, -0.6, 0.165], color: [0.20, 0.55, 0.30], moved: true}
  - {name: vase, shape: cylinder, radius_m: 0.06, height_m: 0.25, position_m: [-4.82, -0.1, 0.745], color: [0.30, 0.60, 0.80], moved: true}
  # Kitchen (x -5..0, y 1.5..5): counter along the north wall, dining table.
  - {name: counter, shape: box, size_m: [3, 0.6, 0.9], position_m: [-2.5, 4.7, 0.45], color: [0.75, 0.75, 0.78]}
  - {name: pyramid, shape: mesh, file: meshes/pyramid.obj, scale: 1.5, position_m: [-3.2, 4.7, 0.9], color: [0.60, 0.20, 0.70], moved: true}
  - {name: fruit, shape: sphere, radius_m: 0.08, position_m: [-1.8, 4.7, 0.98], color: [0.95, 0.60, 0.10], moved: true}
  - {name: dining_table_top, shape: box, size_m: [1.2, 0.8, 0.04], position_m: [-2.5, 3, 0.72], color: [0.80, 0.62, 0.40]}
  - {name: dining_table_leg1, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [-3.05, 2.65, 0.35], color: [0.80, 0.62, 0.40]}
  - {name: dining_table_leg2, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [-3.05, 3.35, 0.35], color: [0.80, 0.62, 0.40]}
  - {name: dining_table_leg3, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [-1.95, 2.65, 0.35], color: [0.80, 0.62, 0.40]}
  - {name: dining_table_leg4, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [-1.95, 3.35, 0.35], color: [0.80, 0.62, 0.40]}
  - {name: prism, shape: mesh, file: meshes/prism.ply, scale: 1.2, position_m: [-2.3, 3.0, 0.74], color: [0.20, 0.60, 0.90], moved: true}
  - {name: can, shape: cylinder, radius_m: 0.06, height_m: 0.22, position_m: [-2.8, 3.1, 0.85], color: [0.20, 0.40, 0.85], moved: true}
  # Bedroom (x 0..5, y -5..0): bed and nightstand against the south wall, wardrobe on the east.
  - {name: bed, shape: box, size_m: [1.6, 2, 0.5], position_m: [3.3, -4, 0.25], color: [0.85, 0.85, 0.95]}
  - {name: bed_head, shape: box, size_m: [1.6, 0.08, 1], position_m: [3.3, -4.96, 0.5], color: [0.45, 0.30, 0.20]}
  - {name: nightstand, shape: box, size_m: [0.4, 0.4, 0.5], position_m: [1.9, -4.8, 0.25], color: [0.45, 0.30, 0.20]}
  - {name: lamp_ball, shape: sphere, radius_m: 0.1, position_m: [1.9, -4.8, 0.6], color: [0.95, 0.90, 0.50], moved: true}
  - {name: wardrobe, shape: box, size_m: [0.6, 1.2, 2], position_m: [4.7, -1.4, 1], color: [0.55, 0.40, 0.28]}
  # Study (x 0..5, y 0..5): desk on the north wall, a stool, a shelf with cubbies on the east wall.
  - {name: desk_top, shape: box, size_m: [1.4, 0.7, 0.04], position_m: [2.5, 4.65, 0.72], color: [0.35, 0.35, 0.40]}
  - {name: desk_leg1, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [1.85, 4.35, 0.35], color: [0.35, 0.35, 0.40]}
  - {name: desk_leg2, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [1.85, 4.95, 0.35], color: [0.35, 0.35, 0.40]}
  - {name: desk_leg3, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [3.15, 4.35, 0.35], color: [0.35, 0.35, 0.40]}
  - {name: desk_leg4, shape: box, size_m: [0.04, 0.04, 0.7], position_m: [3.15, 4.95, 0.35], color: [0.35, 0.35, 0.40]}
  - {name: desk_box, shape: box, size_m: [0.3, 0.2, 0.12], position_m: [2.2, 4.7, 0.8], color: [0.80, 0.60, 0.20], moved: true}
  - {name: desk_can, shape: cylinder, radius_m: 0.05, height_m: 0.18, position_m: [2.9, 4.6, 0.83], color: [0.20, 0.70, 0.40], moved: true}
  - {name: stool, shape: box, size_m: [0.45, 0.45, 0.45], position_m: [2.5, 3.5, 0.225], color: [0.40, 0.25, 0.15]}
  - {name: study_shelf_side_1, shape: box, size_m: [0.35, 0.04, 1.37], position_m: [4.825, 1.52, 0.685], color: [0.50, 0.32, 0.18]}
  - {name: study_shelf_side_2, shape: box, size_m: [0.35, 0.04, 1.37], position_m: [4.825, 2.68, 0.685], color: [0.50, 0.32, 0.18]}
  - {name: study_shelf_divider, shape: box, size_m: [0.35, 0.04, 1.37], position_m: [4.825, 2.1, 0.685], color: [0.50, 0.32, 0.18]}
  - {name: study_shelf_board_0, shape: box, size_m: [0.35, 1.2, 0.04], position_m: [4.825, 2.1, 0.02], color: [0.50, 0.32, 0.18]}
  - {name: study_shelf_board_1, shape: box, size_m: [0.35, 1.2, 0.04], position_m: [4.825, 2.1, 0.45], color: [0.50, 0.32, 0.18]}
  - {name: study_shelf_board_2, shape: box, size_m: [0.35, 1.2, 0.04], position_m: [4.825, 2.1, 0.9], color: [0.50, 0.32, 0.18]}
  - {name: study_shelf_board_3, shape: box, size_m: [0.35, 1.2, 0.04], position_m: [4.825, 2.1, 1.35], color: [0.50, 0.32, 0.18]}
  - {name: shelf_crate, shape: box, size_m: [0.25, 0.3, 0.2], position_m: [4.82, 1.8, 0.14], color: [0.80, 0.30, 0.30], moved: true}
start_pose: {position_m: [-2.5, -1.5, 1.3], rpy_rad: [0.0, 0.3, 0.0]}   # living room, looks along +x, 0.3 rad down
