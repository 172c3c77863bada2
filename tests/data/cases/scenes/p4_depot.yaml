robot: mobile_manipulator
robot_pose: [-0.5, -0.5, 1.0]
objects:
  - name: red_crate_s
    type: box
    color: red
    size: [0.3, 0.3, 0.3]
    pose: [1.5, 0.5, 0.2]
  - name: red_crate_m
    type: box
    color: red
    size: [0.5, 0.5, 0.4]
    pose: [2.6, 0.2, 0.0]
  - name: blue_crate
    type: box
    color: blue
    size: [0.8, 0.6, 0.6]
    pose: [-2.0, 2.0, 0.4]
  - name: green_block
    type: box
    color: green
    size: [0.4, 0.4, 0.4]
    pose: [0.0, 3.2, 0.0]
  - name: big_bench
    type: table
    color: white
    size: [0.8, 2.0, 0.75]
    pose: [3.5, 1.5, 0.0]
  - name: small_desk
    type: table
    color: black
    size: [0.6, 0.8, 0.65]
    pose: [-2.5, -2.0, 2.3]
  - name: yellow_drum
    type: barrel
    color: yellow
    pose: [-3.0, 0.5, 0.0]
  - name: purple_pipe
    type: pipe
    color: purple
    pose: [0.5, -2.5, 0.4]
