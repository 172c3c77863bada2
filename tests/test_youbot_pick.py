"""The youbot picks and places what its short 5-dof arm reaches (SPEC 9.8: opening 0.07 m, payload
0.5 kg, surfaces up to 0.45 m), with pitched grasps ranked by its reach map, and refuses the rest
naming the width, the height, or the two heights no grasp of its arm spans."""
from pathlib import Path

import numpy as np
import pytest

from drake_dcg.execution import run_constraints
from drake_dcg.planning import grasps as gr
from drake_dcg.planning.manipulation import ManipulationError, ManipulationPlanner, Pick, Place
from drake_dcg.planning.placements import PlacementGoal
from drake_dcg.planning.reach_map import reach_score
from drake_dcg.scene.schema import load_scene, parse_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints

SCENE = Path(__file__).parent / "data" / "scenes" / "youbot_kitchen.yaml"


def _pitches():
    g = gr.GRIPPERS["youbot"]
    return (90.0, *g.pitches_deg), g.pregrasp_m


def test_the_reach_map_says_the_youbot_holds_its_gripper_straight_down_only_low():
    pitches, back = _pitches()
    assert reach_score("youbot", pitches, back, 90, 0.06) > 0.1      # a block on the floor, from above
    assert reach_score("youbot", pitches, back, 90, 0.35) == 0.0     # not above a 0.3 m table
    assert max(reach_score("youbot", pitches, back, p, 0.35) for p in (45, 30, 20)) > 0.2  # pitched, it does


@pytest.mark.slow
def test_the_youbot_picks_a_block_off_a_low_table_and_puts_it_on_a_crate_by_friction():
    s = load_scene(SCENE)
    cs = with_implicit_constraints([Constraint("holding", "gripper", "blue_block", stage=1),
                                    Constraint("on", "blue_block", "red_crate", stage=2)], s.names)
    out = run_constraints(s, cs)
    assert out.exit_code == 0, out.violations
    rec = out.recording
    assert rec.grasp == "friction" and out.plan.grasps["blue_block"] == "angled"
    block = rec.objects_3d["blue_block"]
    k1 = int(np.argmin(np.abs(rec.t - rec.stage_ends[0])))
    assert block[k1, 2] - 0.025 > 0.30 + 0.03                       # lifted off the 0.3 m table
    assert rec.fingers[k1] < 0.055                                   # closed on its 0.05 m width
    assert block[-1, 2] - 0.025 == pytest.approx(0.25, abs=0.01)     # resting on the crate's top
    assert np.hypot(block[-1, 0] + 0.4, block[-1, 1] - 1.5) < 0.2
    assert abs(block[-1, 3]) < 0.17 and abs(block[-1, 4]) < 0.17     # upright (SPEC 9.8: <= 10 degrees)
    assert rec.fingers[-1] > 0.06                                    # let go
    for n in ("low_table", "red_crate", "red_cup", "yellow_block", "yellow_chair"):
        assert np.max(np.linalg.norm(rec.objects_3d[n][:, :3] - rec.objects_3d[n][0, :3], axis=1)) < 0.02
    assert out.satisfied


def test_the_youbot_refuses_a_block_above_its_reach_and_a_cup_wider_than_its_opening():
    s = load_scene(SCENE)
    with pytest.raises(ManipulationError) as high:
        ManipulationPlanner(s).plan([Pick("green_block")])
    assert high.value.exit_code == 2 and "0.75 m high" in str(high.value) and "0.45 m" in str(high.value)
    with pytest.raises(ManipulationError) as wide:
        ManipulationPlanner(s).plan([Pick("red_cup")])
    assert wide.value.exit_code == 2 and "0.08 m wide" in str(wide.value) and "opens 0.07 m" in str(wide.value)


def test_a_move_no_grasp_of_the_youbot_spans_exits_3_naming_both_heights():
    objs = [{"name": "tall_box", "type": "box", "color": "red", "size": [0.4, 0.6, 0.4], "pose": [1.1, 0.0, 0.0]},
            {"name": "blue_block", "type": "block", "color": "blue", "pose": [1.0, 0.05, 0.0],
             "rests_on": "tall_box"}]
    s = parse_scene({"robot": "youbot", "robot_pose": [0, 0, 0], "workspace": [-3, 3, -3, 3], "objects": objs},
                    "test.yaml")
    with pytest.raises(ManipulationError) as e:
        ManipulationPlanner(s).plan([Pick("blue_block"), Place("blue_block", PlacementGoal("floor"))])
    assert e.value.exit_code == 3
    assert "tall_box (its top 0.40 m high)" in str(e.value) and "the floor" in str(e.value)


def test_the_youbot_picks_a_block_off_the_floor_from_above():
    s = load_scene(SCENE)
    plan = ManipulationPlanner(s).plan([Pick("yellow_block")])
    assert plan.grasps["yellow_block"] == "top"
    assert [p.name for p in plan.phases] == ["approach", "pre-grasp", "straight-line approach", "close", "lift"]


def test_drake_dcg_scene_says_what_the_youbot_can_pick_up_and_why_not(capsys):
    from drake_dcg.cli import main

    assert main(["scene", str(SCENE)]) == 0
    lines = {}
    name = None
    for line in capsys.readouterr().out.splitlines():
        head = line.split()
        if line.startswith("  ") and not line.startswith("   ") and head:
            name = head[0]
        elif name:
            lines.setdefault(name, []).append(line.strip())
    said = {n: " ".join(v) for n, v in lines.items()}
    assert "can pick up (0.10 kg)" in said["blue_block"] and "can pick up" in said["yellow_block"]
    assert "red_cup is 0.08 m wide; the gripper opens 0.07 m" in said["red_cup"]
    assert "whose top is 0.75 m high; the youbot reaches surfaces up to 0.45 m" in said["green_block"]
