"""Graspability (SPEC 9.8): width against the opening, mass against the payload, the support's
height against the reach, something resting on it; both robots; each reason names the numbers."""
import pytest

from drake_dcg.scene.graspability import (GRASP_CLEARANCE_M, grasp_problems, graspability, is_graspable,
                                          place_problems, support_top)
from drake_dcg.scene.robots import CAPABILITIES, capabilities
from drake_dcg.scene.schema import ROBOTS, load_scene, parse_scene
from drake_dcg.world import WorldModel


def scene(*objects, robot="mobile_manipulator"):
    return parse_scene({"robot": robot, "robot_pose": [0, 0, 0], "objects": list(objects)}, "s.yaml")


def kinds(s, name, robot=None):
    return [p.kind for p in grasp_problems(s, name, robot)]


def test_capabilities_are_spec_numbers_for_both_robots():
    assert set(CAPABILITIES) == set(ROBOTS)
    mm, yb = capabilities("mobile_manipulator"), capabilities("youbot")
    assert (mm.gripper_opening_m, mm.payload_kg, mm.reach_top_m) == (0.14, 1.5, 0.9)
    assert (yb.gripper_opening_m, yb.payload_kg, yb.reach_top_m) == (0.07, 0.5, 0.45)
    with pytest.raises(ValueError, match="r2d2"):
        capabilities("r2d2")


def test_width_against_the_opening_with_clearance():
    s = scene({"name": "red_box", "type": "box", "pose": [2, 0, 0], "mass": 0.5},
              {"name": "fits", "type": "box", "size": [0.3, 0.12, 0.1], "pose": [-2, 0, 0], "mass": 0.5},
              {"name": "tight", "type": "box", "size": [0.3, 0.13, 0.1], "pose": [0, 2, 0], "mass": 0.5})
    [p] = grasp_problems(s, "red_box")
    assert p.kind == "width" and p.refusal == "not-graspable"
    assert p.message.startswith("red_box is 0.40 m wide; the gripper opens 0.14 m")
    assert is_graspable(s, "fits")  # 0.12 + 0.02 = 0.14: exactly the opening
    assert kinds(s, "tight") == ["width"]  # 0.13 + 0.02 > 0.14
    assert GRASP_CLEARANCE_M == 0.02


def test_mass_against_the_payload():
    s = scene({"name": "heavy", "type": "block", "pose": [2, 0, 0], "mass": 1.6},
              {"name": "hammer", "type": "hammer", "pose": [-2, 0, 0]})
    [p] = grasp_problems(s, "heavy")
    assert p.kind == "mass" and "1.60 kg" in p.message and "1.50 kg" in p.message
    assert is_graspable(s, "hammer")  # 0.6 kg, 0.10 m wide: graspable by the mobile manipulator
    # the youbot lifts 0.5 kg and opens 0.07 m: the hammer fails on both counts
    assert kinds(s, "hammer", "youbot") == ["width", "mass"]
    assert "0.50 kg" in grasp_problems(s, "hammer", "youbot")[1].message


def test_height_of_the_support_against_the_reach():
    s = scene({"name": "table", "type": "table", "pose": [2, 0, 0]},
              {"name": "cup", "type": "cup", "pose": [2, 0, 0], "rests_on": "table"},
              {"name": "tb", "type": "block", "pose": [2, 0.3, 0], "rests_on": "table"},
              {"name": "tall", "type": "table", "size": [0.7, 1.2, 1.0], "pose": [-2, 0, 0]},
              {"name": "can", "type": "can", "pose": [-2, 0, 0], "rests_on": "tall"},
              {"name": "block", "type": "block", "pose": [0, 2, 0]})
    assert is_graspable(s, "cup") and support_top(s, "cup") == pytest.approx(0.75)
    [p] = grasp_problems(s, "can")
    assert p.kind == "height" and p.refusal == "too-high" and "1.00 m" in p.message and "0.90 m" in p.message
    # the youbot reaches 0.45 m: the block on the 0.75 m table is too high, the floor block is not
    assert kinds(s, "tb", "youbot") == ["height"]
    assert "0.75 m" in grasp_problems(s, "tb", "youbot")[0].message
    assert is_graspable(s, "block", "youbot")


def test_something_resting_on_it_blocks_the_pick():
    s = scene({"name": "table", "type": "table", "pose": [2, 0, 0]},
              {"name": "b1", "type": "block", "pose": [2, 0, 0], "rests_on": "table"},
              {"name": "b2", "type": "block", "pose": [2, 0, 0], "rests_on": "b1"})
    [p] = grasp_problems(s, "b1")
    assert p.kind == "occupied" and p.refusal == "occupied" and "b2 rests on b1" in p.message
    assert is_graspable(s, "b2")  # a small stack on a 0.75 m table is in reach (top 0.80 m)


def test_placing_needs_a_surface_within_reach():
    s = scene({"name": "table", "type": "table", "pose": [2, 0, 0]},
              {"name": "barrel", "type": "barrel", "pose": [-2, 0, 0]},
              {"name": "shelf", "type": "shelf", "size": [0.4, 1.0, 1.2], "pose": [0, 2, 0]})
    assert place_problems(s, "table") == () and place_problems(s, "floor") == ()
    assert [p.refusal for p in place_problems(s, "barrel")] == ["not-a-surface"]
    [p] = place_problems(s, "shelf")
    assert p.refusal == "too-high" and "1.20 m" in p.message
    assert [p.kind for p in place_problems(s, "table", "youbot")] == ["height"]


def test_kitchen_case_scene_and_world_snapshot_agree():
    s = load_scene("tests/data/cases/scenes/m_kitchen.yaml")
    table = graspability(s)
    assert [n for n, ps in table.items() if not ps] == ["red_cup", "blue_block", "green_can", "yellow_block"]
    assert grasp_problems(s, "red_box")[0].message.startswith("red_box is 0.40 m wide; the gripper opens 0.14 m")
    assert graspability(WorldModel.from_scene(s)) == table
    with pytest.raises(KeyError, match="nothing_here"):
        grasp_problems(s, "nothing_here")
