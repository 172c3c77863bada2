# A room none of the cases were written in: where tutorial 8 tries the learned words.
robot: mobile_manipulator
robot_pose: [0.5, -0.5, 3.14]
objects:
  - {name: green_bucket, type: bucket, color: green, pose: [-2.3, 0.8, 0.0]}
  - {name: blue_bucket, type: bucket, color: blue, pose: [2.1, 1.9, 0.0]}
  - {name: red_box, type: box, color: red, pose: [1.9, -1.7, 0.6]}
  - {name: green_chair, type: chair, color: green, pose: [-1.5, -2.1, 0.0]}
