# Issue 23 item 1: two boxes, so "go to a box, then face it" has two alternatives and each
# must face its own box; a chair as a third object that is not a box.
robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
workspace: [-6, 6, -6, 6]
objects:
  - name: red_box
    type: box
    color: red
    size: [0.4, 0.4, 0.4]
    pose: [0.0, 1.2, 0.0]
  - name: blue_box
    type: box
    color: blue
    size: [0.4, 0.4, 0.4]
    pose: [3.0, 0.0, 0.0]
  - name: yellow_chair
    type: chair
    color: yellow
    size: [0.5, 0.5, 0.9]
    pose: [-2.0, -2.0, 0.0]
