robot: mobile_manipulator
robot_pose: [1.0, -1.5, 1.5708]
objects:
  - name: desk
    type: table
    color: white
    size: [0.8, 1.6, 0.75]
    pose: [1.0, 2.0, 0.0]
  - name: black_chair
    type: chair
    color: black
    size: [0.5, 0.5, 0.9]
    pose: [1.9, 2.0, 3.1416]
  - name: blue_chair
    type: chair
    color: blue
    size: [0.55, 0.55, 1.0]
    pose: [-2.5, 0.5, 0.4]
  - name: green_bottle
    type: bottle
    color: green
    pose: [0.2, 2.4, 0.0]
  - name: red_box
    type: box
    color: red
    size: [0.5, 0.5, 0.5]
    pose: [3.0, -1.0, 0.785]
  - name: fridge_1
    type: fridge
    color: white
    pose: [-2.5, 3.0, 0.0]
