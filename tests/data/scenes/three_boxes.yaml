# Issue 23 items 1-2: three boxes of three colours and a chair, for pronouns after "then"
# whose antecedent has alternatives ("a box", "the red box or the blue box",
# "any box except the green one").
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
  - name: green_box
    type: box
    color: green
    size: [0.4, 0.4, 0.4]
    pose: [0.5, -2.5, 0.0]
  - name: yellow_chair
    type: chair
    color: yellow
    size: [0.5, 0.5, 0.9]
    pose: [-2.0, -2.0, 0.0]
