robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
objects:
  - {name: red_bucket, type: bucket, color: red, pose: [2.2, 1.2, 0.0]}
  - {name: blue_bucket, type: bucket, color: blue, pose: [2.0, -1.5, 0.0]}
  - {name: blue_box, type: box, color: blue, pose: [-1.8, 1.6, 0.0]}
  - {name: green_chair, type: chair, color: green, pose: [-1.6, -1.8, 1.57]}
