robot: youbot
robot_pose: [0.0, -1.0, 1.5708]
objects:
  - name: fridge
    type: fridge
    color: white
    pose: [-2.0, 2.5, -0.7854]
  - name: sink
    type: sink
    pose: [0.0, 2.5, -1.5708]
  - name: counter
    type: table
    color: yellow
    size: [0.6, 1.5, 0.9]
    pose: [2.5, 1.0, 3.1416]
  - name: tall_bottle
    type: bottle
    color: green
    size: [0.1, 0.1, 0.4]
    pose: [1.6, 1.0, 0.0]
  - name: short_bottle
    type: bottle
    color: red
    size: [0.1, 0.1, 0.2]
    pose: [-1.0, 0.0, 0.0]
  - name: orange_box
    type: box
    color: orange
    size: [0.3, 0.3, 0.3]
    pose: [1.5, -2.5, 0.4]
