robot: mobile_manipulator
robot_pose: [0.0, 0.0, 1.5708]
objects:
  - name: rolling_ball
    type: ball
    color: red
    pose: [3.0, 2.0, 0.0]
    velocity: [-0.4, 0.0]
  - name: green_ball
    type: ball
    color: green
    pose: [-2.5, 2.5, 0.0]
  - name: orange_cone
    type: cone
    color: orange
    pose: [0.0, 3.0, 0.0]
  - name: barrel
    type: barrel
    color: blue
    pose: [2.5, -1.5, 0.4]
  - name: package
    type: box
    color: black
    pose: [-2.0, -2.0, 0.2]
