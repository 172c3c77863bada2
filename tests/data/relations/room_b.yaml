robot: mobile_manipulator
robot_pose: [0.0, 0.0, 1.57]
objects:
  - {name: green_box, type: box, color: green, size: [0.4, 0.4, 0.4], pose: [-2.0, 1.0, 0.3]}
  - {name: red_chair, type: chair, color: red, pose: [1.8, 1.4, 0.0]}
  - {name: yellow_crate, type: box, color: yellow, pose: [0.5, -2.2, 0.0]}
