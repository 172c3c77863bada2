# Schema 3 (SPEC 9.8) for the youbot: a low coffee table and a crate within its short arm's reach,
# a block on the floor, and things it cannot pick up (a cup wider than its 0.07 m opening, a block
# on a 0.75 m counter above its 0.45 m reach).
robot: youbot
robot_pose: [0.0, 0.0, 0.0]
workspace: [-3, 3, -3, 3]
objects:
  - name: low_table
    type: table
    color: orange
    size: [0.6, 0.8, 0.3]
    pose: [1.2, 0.0, 0.0]
  - name: red_crate
    type: box
    color: red
    size: [0.4, 0.4, 0.25]
    pose: [-0.4, 1.5, 0.0]
  - name: white_counter
    type: table
    color: white
    size: [0.6, 1.2, 0.75]
    pose: [-1.8, -0.6, 0.0]
  - name: blue_block
    type: block
    color: blue
    pose: [1.0, 0.15, 0.0]
    rests_on: low_table
  - name: red_cup
    type: cup
    color: red
    pose: [1.3, -0.2, 0.0]
    rests_on: low_table
  - name: yellow_block
    type: block
    color: yellow
    pose: [0.6, -1.2, 0.0]
  - name: green_block
    type: block
    color: green
    pose: [-1.8, -0.4, 0.0]
    rests_on: white_counter
  - name: yellow_chair
    type: chair
    color: yellow
    size: [0.5, 0.5, 0.9]
    pose: [1.0, 1.4, -1.5708]
