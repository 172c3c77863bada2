robot: mobile_manipulator
robot_pose: [0.0, 0.0, 1.57]
objects:
  - {name: red_bucket, type: bucket, color: red, pose: [-2.0, 1.0, 0.0]}
  - {name: red_box, type: box, color: red, pose: [2.4, 0.6, 0.0]}
  - {name: blue_box, type: box, color: blue, pose: [1.2, -2.2, 0.3]}
  - {name: green_chair, type: chair, color: green, pose: [-1.2, -2.0, 0.0]}
