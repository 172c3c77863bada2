# Tutorial 10: a room none of the cases were written in.
robot: mobile_manipulator
robot_pose: [0.0, 0.0, 1.57]
workspace: [-4, 4, -4, 4]
objects:
  - {name: red_table, type: table, color: red, size: [0.8, 1.0, 0.75], pose: [0.0, 2.2, 0.0]}
  - {name: white_shelf, type: shelf, color: white, size: [0.4, 1.0, 0.7], pose: [2.5, -1.0, 0.0]}
  - {name: yellow_cup, type: cup, color: yellow, pose: [0.2, 2.3, 0.0], rests_on: red_table}
  - {name: purple_can, type: can, color: purple, pose: [-0.2, 2.0, 0.0], rests_on: red_table}
  - {name: red_block, type: block, color: red, pose: [2.5, -1.2, 0.0], rests_on: white_shelf}
  - {name: green_block, type: block, color: green, pose: [-2.0, -1.0, 0.0]}
  - {name: blue_chair, type: chair, color: blue, size: [0.5, 0.5, 0.9], pose: [-2.0, 2.0, 0.0]}
