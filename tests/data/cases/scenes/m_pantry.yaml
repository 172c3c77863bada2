# Schema 3 (SPEC 9.8) refusals: a cup on a high shelf-top (too high), a block under another
# (occupied), a heavy pipe (too heavy), a barrel (not a surface). Used by
# tests/test_manipulation_language.py.
robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
workspace: [-4, 4, -4, 4]
objects:
  - name: tall_table
    type: table
    color: white
    size: [0.6, 0.6, 1.2]
    pose: [2.0, 0.0, 0.0]
  - name: red_cup
    type: cup
    color: red
    pose: [2.0, 0.0, 0.0]
    rests_on: tall_table
  - name: low_table
    type: table
    color: orange
    size: [0.8, 0.8, 0.6]
    pose: [-2.0, 0.0, 0.0]
  - name: green_block
    type: block
    color: green
    pose: [-2.0, 0.0, 0.0]
    rests_on: low_table
  - name: blue_block
    type: block
    color: blue
    pose: [-2.0, 0.0, 0.0]
    rests_on: green_block
  - name: grey_pipe
    type: pipe
    color: purple
    size: [0.06, 0.06, 0.8]
    mass: 3.0
    pose: [0.0, 2.0, 0.0]
  - name: black_barrel
    type: barrel
    color: black
    pose: [0.0, -2.0, 0.0]
