# Tutorial 10: a workbench and a shelf with small things on them (schema 3, SPEC 9.8).
robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
workspace: [-4, 4, -4, 4]
objects:
  - {name: orange_table, type: table, color: orange, size: [0.8, 1.2, 0.75], pose: [2.0, 0.0, 0.0]}
  - {name: black_shelf, type: shelf, color: black, size: [0.4, 1.0, 0.7], pose: [0.0, 2.6, 1.5708]}
  - {name: red_cup, type: cup, color: red, pose: [1.8, 0.3, 0.0], rests_on: orange_table}
  - {name: blue_block, type: block, color: blue, pose: [2.1, -0.3, 0.0], rests_on: orange_table}
  - {name: green_can, type: can, color: green, pose: [0.3, 2.6, 0.0], rests_on: black_shelf}
  - {name: yellow_block, type: block, color: yellow, pose: [0.5, -1.5, 0.0]}
  - {name: orange_chair, type: chair, color: orange, size: [0.5, 0.5, 0.9], pose: [-1.5, -1.5, 0.0]}
