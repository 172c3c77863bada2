robot: mobile_manipulator
robot_pose: [-2.0, -2.0, 0.5]
objects:
  - name: couch
    type: couch
    color: purple
    pose: [1.0, 1.0, -1.5708]
  - name: red_chair
    type: chair
    color: red
    pose: [1.0, -0.2, 1.5708]
  - name: green_chair
    type: chair
    color: green
    pose: [1.0, 2.15, -1.5708]
  - name: yellow_ball
    type: ball
    color: yellow
    pose: [2.7, 1.15, 0.0]
  - name: coffee_table
    type: table
    color: black
    size: [0.6, 0.6, 0.5]
    pose: [-1.5, 1.5, 0.0]
  - name: blue_ball
    type: ball
    color: blue
    size: [0.2, 0.2, 0.2]
    pose: [-1.5, 2.4, 0.0]
