robot: youbot
robot_pose: [-1.0, 1.0, -0.7854]
objects:
  - name: workbench
    type: table
    color: black
    size: [0.6, 1.8, 0.9]
    pose: [2.5, 0.0, 1.5708]
  - name: yellow_hammer
    type: hammer
    color: yellow
    pose: [2.5, 0.8, 0.3]
  - name: red_barrel
    type: barrel
    color: red
    pose: [0.5, -2.5, 0.0]
  - name: blue_barrel
    type: barrel
    color: blue
    size: [0.5, 0.5, 0.7]
    pose: [-2.5, -1.5, 0.0]
  - name: orange_cone
    type: cone
    color: orange
    pose: [0.8, 2.5, 0.6]
  - name: black_pipe
    type: pipe
    color: black
    pose: [-2.0, 3.0, 0.8]
