robot: mobile_manipulator
robot_pose: [0.5, -0.5, 0.3]
objects:
  - name: small_red_box
    type: box
    color: red
    size: [0.3, 0.3, 0.3]
    pose: [2.2, 0.0, 0.0]
  - name: big_red_box
    type: box
    color: red
    size: [0.6, 0.6, 0.5]
    pose: [-1.5, 2.2, 0.6]
  - name: blue_cube
    type: box
    color: blue
    size: [0.35, 0.35, 0.35]
    pose: [2.4, -2.2, 0.4]
  - name: white_table
    type: table
    color: white
    pose: [3.3, 0.4, 1.5708]
  - name: yellow_chair
    type: chair
    color: yellow
    pose: [0.0, 2.0, -0.8]
  - name: black_chair
    type: chair
    color: black
    size: [0.45, 0.45, 0.8]
    pose: [-1.0, -2.0, 2.5]
  - name: green_ball
    type: ball
    color: green
    pose: [1.0, 2.8, 0.0]
  - name: green_crate
    type: box
    color: green
    size: [0.45, 0.45, 0.45]
    pose: [3.6, 1.3, 0.3]
