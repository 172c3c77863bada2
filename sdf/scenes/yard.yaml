# A yard: traffic cones, a barrel, a pipe and tools lying on the ground.
# Good for "drive to the hammer while staying away from the orange cone",
# "face the barrel", "reach the pipe with your gripper".
robot: mobile_manipulator
robot_pose: [-3.0, 0.0, 0.0]
workspace: [-6, 6, -5, 5]
objects:
  - name: orange_cone
    type: cone
    color: orange
    size: [0.3, 0.3, 0.5]
    pose: [-0.5, 0.8, 0.0]
  - name: orange_cone_2
    type: cone
    color: orange
    size: [0.3, 0.3, 0.5]
    pose: [-0.5, -0.8, 0.0]
  - name: blue_barrel
    type: barrel
    color: blue
    size: [0.6, 0.6, 0.9]
    pose: [2.5, 2.0, 0.0]
  - name: black_pipe
    type: pipe
    color: black
    size: [1.2, 0.12, 0.12]
    pose: [1.5, -2.2, 0.4]
  - name: yellow_hammer
    type: hammer
    color: yellow
    size: [0.35, 0.1, 0.05]
    pose: [2.0, 0.0, 1.2]
  - name: green_ball
    type: ball
    color: green
    size: [0.3, 0.3, 0.3]
    pose: [-2.0, 2.5, 0.0]
  - name: purple_crate
    type: box
    color: purple
    size: [0.6, 0.5, 0.45]
    pose: [4.0, -1.0, 0.2]
