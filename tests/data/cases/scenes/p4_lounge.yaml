robot: mobile_manipulator
robot_pose: [-1.0, 1.0, -1.2]
workspace: [-5, 5, -5, 5]
objects:
  - name: purple_couch
    type: couch
    color: purple
    pose: [1.5, 2.5, -1.5708]
  - name: tall_chair
    type: chair
    color: black
    size: [0.5, 0.5, 1.1]
    pose: [1.5, 3.6, -1.5708]
  - name: short_chair
    type: chair
    color: red
    size: [0.45, 0.45, 0.7]
    pose: [-2.5, -1.0, 0.3]
  - name: green_ball
    type: ball
    color: green
    pose: [1.8, 1.4, 0.0]
  - name: white_ball
    type: ball
    color: white
    size: [0.25, 0.25, 0.25]
    pose: [-2.6, 2.2, 0.0]
  - name: orange_cone
    type: cone
    color: orange
    pose: [3.5, 0.0, 0.0]
  - name: low_table
    type: table
    color: white
    size: [0.6, 0.6, 0.45]
    pose: [-2.0, 3.6, 0.785]
