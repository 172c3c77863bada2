robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
objects:
  - name: white_fridge
    type: fridge
    color: white
    pose: [-2.0, 2.5, -1.5708]
  - name: white_sink
    type: sink
    color: white
    pose: [-0.5, 2.6, -1.5708]
  - name: orange_counter
    type: table
    color: orange
    size: [0.6, 1.5, 0.9]
    pose: [2.5, 1.5, 0.0]
  - name: red_jug
    type: bottle
    color: red
    pose: [1.9, 0.6, 0.0]
  - name: green_bottle
    type: bottle
    color: green
    size: [0.1, 0.1, 0.4]
    pose: [-1.2, 1.2, 0.0]
  - name: yellow_hammer
    type: hammer
    color: yellow
    pose: [1.0, -1.5, 0.5]
  - name: blue_box
    type: box
    color: blue
    size: [0.5, 0.4, 0.3]
    pose: [-1.5, -1.5, 0.3]
