# Tutorial 10: a second room of the workshop (the cases' other scene).
robot: mobile_manipulator
robot_pose: [0.5, 0.5, 3.14]
workspace: [-4, 4, -4, 4]
objects:
  - {name: white_table, type: table, color: white, size: [0.7, 1.4, 0.75], pose: [-2.0, 0.5, 0.0]}
  - {name: purple_box, type: box, color: purple, size: [0.5, 0.5, 0.4], pose: [1.5, -2.0, 0.0]}
  - {name: blue_cup, type: cup, color: blue, pose: [-2.0, 0.9, 0.0], rests_on: white_table}
  - {name: red_can, type: can, color: red, pose: [-2.1, 0.0, 0.0], rests_on: white_table}
  - {name: green_block, type: block, color: green, pose: [1.5, -2.0, 0.0], rests_on: purple_box}
  - {name: black_cup, type: cup, color: black, pose: [2.0, 1.5, 0.0]}
  - {name: yellow_barrel, type: barrel, color: yellow, size: [0.6, 0.6, 0.9], pose: [0.0, 2.5, 0.0]}
