# Issue 23 item 12: exceptions with a place ("any box except the box on your left / near the
# chair"). From the robot at the origin facing +x: blue_box on the left, green_box ahead,
# red_box behind on the right and next to the chair.
robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
workspace: [-6, 6, -6, 6]
objects:
  - name: red_box
    type: box
    color: red
    size: [0.4, 0.4, 0.4]
    pose: [-1.4, -2.0, 0.0]
  - name: blue_box
    type: box
    color: blue
    size: [0.4, 0.4, 0.4]
    pose: [0.5, 2.0, 0.0]
  - name: green_box
    type: box
    color: green
    size: [0.4, 0.4, 0.4]
    pose: [3.0, 0.0, 0.0]
  - name: yellow_chair
    type: chair
    color: yellow
    size: [0.5, 0.5, 0.9]
    pose: [-2.0, -2.0, 0.0]
