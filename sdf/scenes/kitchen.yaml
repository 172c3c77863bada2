# A kitchen: appliances along the walls, a table with a chair, things on the floor.
# Good for "go to the sink", "put your hand near the bottle", "approach the
# left of the table", "touch the red box", "face the fridge".
robot: mobile_manipulator
robot_pose: [-0.5, -2.0, 1.57]
workspace: [-4, 4, -4, 4]
objects:
  - name: white_fridge
    type: fridge
    color: white
    size: [0.7, 0.7, 1.8]
    pose: [-3.0, 2.8, 0.0]
  - name: white_sink
    type: sink
    color: white
    size: [0.5, 0.6, 0.9]
    pose: [-0.8, 3.2, -1.57]
  - name: black_counter
    type: table
    color: black
    size: [0.6, 1.6, 0.9]
    pose: [3.1, 1.0, 3.14]
  - name: orange_table
    type: table
    color: orange
    size: [0.8, 1.2, 0.75]
    pose: [1.2, 0.6, 1.57]
  - name: red_chair
    type: chair
    color: red
    size: [0.45, 0.45, 0.9]
    pose: [1.2, -0.35, 1.57]
  - name: green_bottle
    type: bottle
    color: green
    size: [0.1, 0.1, 0.3]
    pose: [-1.5, 0.2, 0.0]
  - name: red_box
    type: box
    color: red
    size: [0.4, 0.4, 0.4]
    pose: [1.8, -2.2, 0.3]
