# A living room: a couch, a coffee table, chairs and toys.
# Good for "go behind the couch", "approach the front of the sofa",
# "go to the chair nearest the table", "touch the small box".
robot: mobile_manipulator
robot_pose: [0.0, -2.5, 1.57]
workspace: [-5, 5, -5, 5]
objects:
  - name: blue_couch
    type: couch
    color: blue
    size: [0.9, 2.0, 0.8]
    pose: [0.0, 2.5, -1.57]
  - name: black_table
    type: table
    color: black
    size: [0.6, 1.0, 0.45]
    pose: [0.0, 1.0, 1.57]
  - name: white_chair
    type: chair
    color: white
    size: [0.5, 0.5, 0.9]
    pose: [-2.0, 1.0, 0.0]
  - name: white_chair_2
    type: chair
    color: white
    size: [0.5, 0.5, 0.9]
    pose: [2.0, 1.0, 3.14]
  - name: red_ball
    type: ball
    color: red
    size: [0.25, 0.25, 0.25]
    pose: [-1.8, -1.0, 0.0]
  - name: small_box
    type: box
    color: yellow
    size: [0.25, 0.25, 0.25]
    pose: [1.5, -1.2, 0.5]
  - name: big_box
    type: box
    color: yellow
    size: [0.6, 0.6, 0.5]
    pose: [3.0, -2.0, 0.0]
