# The in_line relation's training rooms (tests/relations/in_line.py): a few objects, turned.
robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
objects:
  - {name: red_box, type: box, color: red, size: [0.4, 0.4, 0.4], pose: [2.2, 1.2, 0.0]}
  - {name: blue_crate, type: box, color: blue, pose: [2.0, -1.5, 0.5]}
  - {name: green_chair, type: chair, color: green, pose: [-1.6, -1.8, 1.57]}
