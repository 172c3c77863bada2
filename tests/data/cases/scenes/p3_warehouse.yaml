robot: mobile_manipulator
robot_pose: [-3.0, -3.0, 0.7854]
objects:
  - name: big_crate
    type: box
    color: red
    size: [1.0, 0.8, 0.8]
    pose: [1.0, -2.0, 0.3]
  - name: small_crate
    type: box
    color: red
    size: [0.3, 0.3, 0.3]
    pose: [-1.0, 1.0, 0.0]
  - name: blue_crate
    type: box
    color: blue
    size: [0.6, 0.6, 0.6]
    pose: [2.5, 2.2, 1.0]
  - name: yellow_crate
    type: box
    color: yellow
    size: [0.5, 0.4, 1.0]
    pose: [-3.0, 2.0, 0.0]
  - name: green_drum
    type: barrel
    color: green
    pose: [3.5, -3.5, 0.0]
  - name: orange_pylon
    type: cone
    color: orange
    pose: [0.0, -3.5, 0.0]
  - name: packing_table
    type: table
    color: white
    pose: [2.5, 1.0, 0.0]
