"""Grasp choice, placements and honest refusals of the manipulation planner (SPEC 9.8); no simulation."""
import math

import numpy as np
import pytest

from drake_dcg.planning import grasps as gr
from drake_dcg.planning import placements as pl
from drake_dcg.planning.manipulation import (ManipulationError, ManipulationPlanner, Pick, Place,
                                             steps_from_constraints)
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint


def scene(objects, robot="mobile_manipulator", pose=(0.0, 0.0, 0.0)):
    return parse_scene({"robot": robot, "robot_pose": list(pose), "workspace": [-4, 4, -4, 4],
                        "objects": objects}, "test.yaml")


TABLE = {"name": "oak_table", "type": "table", "size": [0.8, 1.2, 0.75], "pose": [1.2, 0.0, 0.0]}


def test_block_is_grasped_from_above_across_its_narrow_axis():
    s = scene([TABLE, {"name": "blue_block", "type": "block", "size": [0.05, 0.08, 0.05],
                       "pose": [1.1, 0.2, 0.3], "rests_on": "oak_table"}])
    block = s.object("blue_block")
    X_WO = gr.object_X_WO(block.pose, block.z)
    best = gr.ranked("mobile_manipulator", block, X_WO, [s.object("oak_table")], {"oak_table": 0.0}, block.z)[0]
    assert best.kind == "top"
    X_WG = best.X_WG(X_WO)
    # Approach straight down, fingers closing along the block's 0.05 m axis (its x, yawed 0.3 rad).
    assert np.allclose(X_WG.rotation().col(2), [0, 0, -1], atol=1e-9)
    opening = X_WG.rotation().col(1)
    assert abs(abs(opening @ [math.cos(0.3), math.sin(0.3), 0.0]) - 1.0) < 1e-9
    assert best.width_m == pytest.approx(0.05)
    # Fingertips keep 0.02 m (SPEC 4) above the table top, the palm above the block.
    tip_z = X_WG.translation()[2] - 0.015
    assert tip_z >= 0.75 + 0.02 and X_WG.translation()[2] + 0.055 > 0.75 + 0.05


def test_tall_bottle_is_grasped_from_the_side_facing_the_robot():
    s = scene([{"name": "green_bottle", "type": "bottle", "pose": [1.0, 0.0, 0.0]}])
    b = s.object("green_bottle")
    X_WO = gr.object_X_WO(b.pose, 0.0)
    best = gr.ranked("mobile_manipulator", b, X_WO, [], {}, 0.0, robot_xy=(0.0, 0.0))[0]
    assert best.kind == "side"
    assert best.X_WG(X_WO).rotation().col(2) @ [1, 0, 0] > 0.99  # approaching from the robot's side


def test_a_neighbour_rules_out_grasps_whose_open_fingers_would_touch_it():
    block = {"name": "blue_block", "type": "block", "pose": [1.2, 0.0, 0.0], "rests_on": "oak_table"}
    wall = {"name": "tall_box", "type": "box", "size": [0.3, 0.05, 0.3], "pose": [1.2, 0.08, 0.0],
            "rests_on": "oak_table"}
    s = scene([TABLE, block, wall])
    b = s.object("blue_block")
    X_WO = gr.object_X_WO(b.pose, b.z)
    free = gr.ranked("mobile_manipulator", b, X_WO, [s.object("oak_table")], {"oak_table": 0.0}, b.z)
    crowded = gr.ranked("mobile_manipulator", b, X_WO, [s.object("oak_table"), s.object("tall_box")],
                        {"oak_table": 0.0, "tall_box": 0.75}, b.z)
    assert 0 < len(crowded) < len(free)
    for g in crowded:  # the fingers never open towards the box 8 cm to the block's left
        assert abs(g.X_WG(X_WO).rotation().col(1)[1]) < 1e-6


@pytest.mark.parametrize("robot, obj, why", [
    ("mobile_manipulator", {"name": "red_box", "type": "box", "size": [0.4, 0.4, 0.4], "pose": [1.0, 0, 0]},
     "red_box is 0.40 m wide; the gripper opens 0.14 m"),
    ("youbot", {"name": "steel_hammer", "type": "hammer", "size": [0.35, 0.04, 0.05], "pose": [1.0, 0, 0]},
     "steel_hammer weighs 0.60 kg; the robot carries at most 0.50 kg"),
    ("youbot", {"name": "red_cup", "type": "cup", "size": [0.04, 0.04, 0.1], "pose": [1.0, 0, 0],
                "rests_on": "oak_table"}, "red_cup rests 0.75 m high; this robot picks from surfaces at most 0.45 m high"),
])
def test_refusals_name_width_mass_or_height(robot, obj, why):
    objs = [obj] + ([TABLE] if obj.get("rests_on") else [])
    if obj.get("rests_on"):
        obj["pose"] = [1.2, 0.0, 0.0]
    with pytest.raises(ManipulationError) as e:
        ManipulationPlanner(scene(objs, robot=robot)).plan([Pick(obj["name"])])
    assert e.value.exit_code == 2 and why in str(e.value)


def test_an_object_with_something_on_it_is_not_picked_up():
    s = scene([TABLE, {"name": "red_block", "type": "block", "pose": [1.2, 0, 0], "rests_on": "oak_table"},
               {"name": "blue_block", "type": "block", "pose": [1.2, 0, 0], "rests_on": "red_block"}])
    with pytest.raises(ManipulationError, match="blue_block rests on it") as e:
        ManipulationPlanner(s).plan([Pick("red_block")])
    assert e.value.exit_code == 2


def test_placements_lie_inset_on_the_top_and_clear_of_what_stands_there():
    s = scene([TABLE, {"name": "blue_block", "type": "block", "pose": [0.0, 1.5, 0.0]},
               {"name": "red_cup", "type": "cup", "pose": [1.2, 0.0, 0.0], "rests_on": "oak_table"}])
    objects = {o.name: o for o in s.objects}
    bottoms = {o.name: o.z for o in s.objects}
    supports = {o.name: o.rests_on or "floor" for o in s.objects}
    cands = pl.sample(objects, bottoms, supports, "blue_block", pl.PlacementGoal("oak_table"), robot_xy=(0, 0))
    assert cands
    cup = objects["red_cup"]
    for x, y, yaw, z in cands:
        assert z == pytest.approx(0.75)
        assert abs(x - 1.2) <= 0.4 - 0.025 + 1e-9 and abs(y) <= 0.6 - 0.025 + 1e-9
        assert pl.footprint_gap((x, y, yaw), (0.05, 0.05), cup.pose, cup.size) >= pl.CLEAR_M / 2 * 2 - 1e-9
    near = pl.sample(objects, bottoms, supports, "blue_block", pl.PlacementGoal("oak_table", near="red_cup"))
    assert near and all(pl.footprint_gap(p[:3], (0.05, 0.05), cup.pose, cup.size) <= 0.15 for p in near)


def test_no_room_on_a_full_surface_exits_3_naming_it():
    s = scene([TABLE, {"name": "blue_block", "type": "block", "pose": [0.6, 0.4, 0.0]},
               {"name": "small_box", "type": "box", "size": [0.1, 0.1, 0.1], "pose": [0.0, 1.2, 0.0]},
               {"name": "big_block", "type": "block", "size": [0.1, 0.1, 0.05], "pose": [0.0, 1.2, 0.0],
                "rests_on": "small_box"}])
    with pytest.raises(ManipulationError, match="no room on small_box") as e:
        ManipulationPlanner(s).plan([Place("blue_block", pl.PlacementGoal("small_box"))])
    assert e.value.exit_code == 3


def test_staged_set_becomes_pick_then_place():
    s = scene([TABLE, {"name": "blue_block", "type": "block", "pose": [1.2, 0, 0], "rests_on": "oak_table"},
               {"name": "red_box", "type": "box", "pose": [0, 1.5, 0]}])
    cs = [Constraint("holding", "gripper", "blue_block", stage=1), Constraint("on", "blue_block", "red_box", stage=2)]
    steps = steps_from_constraints(cs, s)
    assert steps == [Pick("blue_block", 1), Place("blue_block", pl.PlacementGoal("red_box"), 2)]
    near = [Constraint("proximity", "blue_block", "red_box")]
    (place,) = steps_from_constraints(near, s)
    assert place.goal == pl.PlacementGoal("floor", "red_box", 0.15)


@pytest.mark.parametrize("robot, opening, force", [("mobile_manipulator", 0.14, 40.0), ("youbot", 0.07, 20.0)])
def test_fingers_open_to_the_robots_stroke_with_a_force_limit(robot, opening, force):
    from pydrake.multibody.plant import MultibodyPlant

    from drake_dcg.scene.build import add_robot
    from drake_dcg.scene.robots import capabilities

    plant = MultibodyPlant(0.0)
    instance = add_robot(plant, robot)
    plant.Finalize()
    joints = [plant.GetJointByName(f"finger_{side}_joint", instance) for side in ("left", "right")]
    assert sum(j.position_upper_limits()[0] for j in joints) == pytest.approx(opening)
    assert capabilities(robot).gripper_opening_m == pytest.approx(opening)
    assert gr.GRIPPERS[robot].opening_m == pytest.approx(opening)
    for j in joints:  # position-controlled (a PD controller) with the effort limit as the squeeze
        actuator = next(plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices(instance)
                        if plant.get_joint_actuator(i).joint().name() == j.name())
        assert actuator.has_controller() and actuator.effort_limit() == pytest.approx(force)


def test_run_refuses_an_object_too_wide_with_exit_2_naming_width_and_opening(tmp_path):
    import json
    import subprocess
    import sys
    from pathlib import Path

    scene_file = Path(__file__).parent / "data" / "cases" / "scenes" / "m_kitchen.yaml"
    cs = tmp_path / "set.json"
    cs.write_text(json.dumps([{"relation": "holding", "parent": "gripper", "child": "red_box"}]))
    out = tmp_path / "out.json"
    p = subprocess.run([sys.executable, "-m", "drake_dcg", "run", "--constraints", str(cs), "--scene", str(scene_file),
                        "--json", str(out), "-q"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 2
    assert "red_box is 0.40 m wide; the gripper opens 0.14 m" in p.stderr
    doc = json.loads(out.read_text())
    assert doc["plan"]["success"] is False and doc["satisfied"] is False and "trajectory" not in doc
