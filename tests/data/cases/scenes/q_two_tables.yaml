robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
workspace: [-4, 4, -4, 4]
objects:
  - {name: orange_table, type: table, color: orange, size: [0.8, 1.2, 0.75], pose: [2.0, 0.0, 0.0]}
  - {name: white_table, type: table, color: white, size: [0.8, 1.2, 0.75], pose: [-2.0, 1.0, 0.0]}
  - {name: red_cup, type: cup, color: red, pose: [2.0, 0.2, 0.0], rests_on: orange_table}
  - {name: green_can, type: can, color: green, pose: [0.0, -1.5, 0.0]}
  - {name: blue_block, type: block, color: blue, pose: [-2.0, 1.2, 0.0], rests_on: white_table}
  - {name: yellow_block, type: block, color: yellow, pose: [1.0, 2.0, 0.0]}
