# One object moving: the blue crate glides across at 0.4 m/s (a cart on
# casters, SPEC section 1); the planner must aim where it will be.
# Good for "go to the blue crate", "move near the blue crate while avoiding
# the red box", "touch the green box".
robot: mobile_manipulator
robot_pose: [0.0, 0.0, 0.0]
workspace: [-6, 6, -6, 6]
objects:
  - name: blue_crate
    type: box
    color: blue
    size: [0.6, 0.5, 0.5]
    pose: [3.0, -2.0, 0.0]
    velocity: [0.0, 0.4]
  - name: red_box
    type: box
    color: red
    size: [0.4, 0.4, 0.4]
    pose: [1.0, 2.6, 0.0]
  - name: green_box
    type: box
    color: green
    size: [0.4, 0.4, 0.4]
    pose: [-1.5, -1.5, 0.0]
  - name: yellow_cone
    type: cone
    color: yellow
    size: [0.3, 0.3, 0.5]
    pose: [4.0, 1.0, 0.0]
