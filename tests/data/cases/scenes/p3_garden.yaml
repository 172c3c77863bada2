robot: mobile_manipulator
robot_pose: [0.5, 0.0, 3.1416]
objects:
  - name: green_ball
    type: ball
    color: green
    pose: [-2.0, 1.0, 0.0]
  - name: big_cone
    type: cone
    color: orange
    size: [0.5, 0.5, 0.8]
    pose: [-2.5, -1.5, 0.0]
  - name: small_cone
    type: cone
    color: orange
    size: [0.25, 0.25, 0.4]
    pose: [2.0, 2.0, 0.0]
  - name: garden_bench
    type: table
    color: white
    size: [0.5, 1.5, 0.45]
    pose: [-1.0, 3.0, 0.3]
  - name: black_barrel
    type: barrel
    color: black
    pose: [3.0, -1.5, 0.0]
  - name: blue_jug
    type: bottle
    color: blue
    pose: [-1.36, 4.15, 0.0]
  - name: white_chair
    type: chair
    color: white
    pose: [1.8, 3.6, -2.0]
