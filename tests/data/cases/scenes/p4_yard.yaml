robot: youbot
robot_pose: [1.0, -2.0, 2.0]
objects:
  - name: tall_cone
    type: cone
    color: orange
    size: [0.3, 0.3, 0.7]
    pose: [3.0, -0.5, 0.0]
  - name: short_cone
    type: cone
    color: orange
    pose: [-1.0, 0.5, 0.0]
  - name: black_drum
    type: barrel
    color: black
    pose: [3.2, 0.45, 0.0]
  - name: green_tube
    type: pipe
    color: green
    size: [1.5, 0.12, 0.12]
    pose: [0.0, 2.5, 0.6]
  - name: red_sphere
    type: ball
    color: red
    size: [0.35, 0.35, 0.35]
    pose: [-2.0, -1.0, 0.0]
  - name: yellow_bench
    type: table
    color: yellow
    size: [0.5, 1.6, 0.5]
    pose: [-2.5, 2.5, 1.2]
