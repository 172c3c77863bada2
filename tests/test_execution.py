"""Execution: the SPEC judge on recordings, and plan -> simulate -> judge end to end."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from drake_dcg.cases import load_cases
from drake_dcg.execution import (EXIT_NO_PLAN, EXIT_OK, EXIT_UNSATISFIED, Recording, judge,
                                 run_constraints)
from drake_dcg.planning.planner import PlannerOptions
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import with_implicit_constraints

CASES = Path(__file__).parent / "data" / "cases" / "freeform.jsonl"
DEFAULT = dict(robot="mobile_manipulator", objects=[
    dict(name="red_box", type="box", color="red", size=[0.4, 0.4, 0.4], pose=[2.0, 1.0, 0.0]),
    dict(name="blue_crate", type="box", color="blue", size=[0.6, 0.5, 0.5], pose=[2.0, -0.2, 0.0]),
    dict(name="green_box", type="box", color="green", pose=[0.6, -2.2, 0.0]),
    dict(name="yellow_chair", type="chair", color="yellow", pose=[-1.6, 1.3, 0.0])])


def full(scene, cs):
    return with_implicit_constraints(cs, scene.names)


# -- the judge on hand-made recordings ---------------------------------------------------

def _recording(base, box_poses, robot_distance):
    n = len(base)
    return Recording(t=np.arange(n) * 0.05, base=np.array(base, float), gripper=np.zeros((n, 3)),
                     objects={"red_box": np.array(box_poses, float)},
                     robot_distance={"red_box": np.array(robot_distance, float)},
                     gripper_distance={"red_box": np.array(robot_distance, float)})


def _one_box_scene():
    return parse_scene(dict(robot="mobile_manipulator",
                            objects=[dict(name="red_box", type="box", pose=[2.0, 0.0, 0.0])]))


def test_terminal_is_judged_at_last_sample_against_the_object_then():
    scene = _one_box_scene()
    # The base ends at x = 1.0; the box started at 2.0 (1.0 - 0.8 away: too far) but slid to 1.5.
    rec = _recording([[0, 0, 0], [0.5, 0, 0], [1.0, 0, 0]], [[2.0, 0, 0], [1.8, 0, 0], [1.5, 0, 0]], [1, 1, 0.3])
    j = judge(rec, [C("proximity", "base", "red_box")], scene)
    assert j.satisfied
    assert j.verdicts[0].margin == pytest.approx(0.8 - 0.3)
    assert j.verdicts[0].at_s == pytest.approx(0.1)


def test_path_constraint_fails_at_any_sample():
    scene = _one_box_scene()
    rec = _recording([[0, 0, 0]] * 3, [[2.0, 0, 0]] * 3, [0.5, 0.01, 0.5])
    c = C("contact", "robot", "red_box", "path", "inverted")
    j = judge(rec, [c], scene)
    assert not j.satisfied and not j.verdicts[0].holds
    assert j.verdicts[0].margin == pytest.approx(0.01 - 0.02)
    assert j.verdicts[0].at_s == pytest.approx(0.05)
    assert "never touching red_box" in j.violations[0]
    # The same distances satisfy the terminal window (only the last sample counts).
    assert judge(rec, [C("contact", "robot", "red_box", "terminal", "inverted")], scene).satisfied


def test_unmeasured_contact_is_not_assumed_satisfied():
    scene = _one_box_scene()
    rec = _recording([[0, 0, 0]] * 2, [[2.0, 0, 0]] * 2, [0.5, 0.5])
    rec.robot_distance = {}
    assert not judge(rec, [C("contact", "robot", "red_box", "path", "inverted")], scene).satisfied


def test_recording_json_keeps_last_sample_and_rate():
    rec = _recording([[i * 0.01, 0, 0] for i in range(51)], [[2.0, 0, 0]] * 51, [1.0] * 51)
    rec.t = np.linspace(0.0, 1.0, 51)  # 50 Hz
    out = rec.to_json(20.0)
    assert set(out) >= {"t", "base", "gripper", "objects"}
    assert out["t"][-1] == pytest.approx(1.0)
    assert max(np.diff(out["t"])) <= 0.05 + 1e-9
    assert len(out["base"]) == len(out["t"]) == len(out["objects"]["red_box"])


# -- end to end ---------------------------------------------------------------------------

def _check_trajectory_json(out, scene):
    tr = out["trajectory"]
    assert tr["t"][0] == 0.0 and max(np.diff(tr["t"])) <= 0.05 + 1e-6
    assert len(tr["base"]) == len(tr["t"]) == len(tr["gripper"])
    assert set(tr["objects"]) == set(scene.names)
    assert len(tr["joint_names"]) == len(tr["q"][0])
    json.dumps(out)


@pytest.mark.slow
def test_static_scene_near_two_boxes_no_collision():
    scene = parse_scene(DEFAULT)
    cs = full(scene, [C("proximity", "base", "red_box"), C("proximity", "base", "blue_crate")])
    out = run_constraints(scene, cs)
    assert out.exit_code == EXIT_OK, out.violations
    j = out.to_json()
    assert j["satisfied"] is True and j["plan"]["success"] is True
    assert set(j["plan"]) == {"success", "solve_s", "duration_s"}
    _check_trajectory_json(j, scene)
    rec = out.recording
    for name in scene.names:
        assert rec.robot_distance[name].min() >= 0.02
    assert out.sim_real_time_factor > 0.3
    # Objects stood still (nothing was pushed).
    assert np.abs(rec.objects["red_box"][-1] - rec.objects["red_box"][0]).max() < 1e-3


@pytest.mark.slow
def test_moving_target_robot_still_ends_near_it():
    scene = parse_scene(dict(robot="mobile_manipulator", objects=[
        dict(name="red_box", type="box", pose=[2.0, 0.5, 0.0], velocity=[0.5, 0.0])]))
    out = run_constraints(scene, full(scene, [C("proximity", "base", "red_box")]))
    assert out.exit_code == EXIT_OK, out.violations
    rec = out.recording
    assert rec.objects["red_box"][-1][0] - 2.0 > 2.0  # it glided more than 2 m
    from drake_dcg.geometry import rect_distance
    assert rect_distance(rec.base[-1][:2], rec.objects["red_box"][-1], (0.4, 0.4)) <= 0.8


@pytest.mark.slow
def test_moving_obstacle_that_would_hit_the_first_plan():
    scene = parse_scene(dict(robot="mobile_manipulator", objects=[
        dict(name="red_box", type="box", pose=[3.0, 0.0, 0.0]),
        dict(name="cart", type="box", pose=[1.5, -2.5, 0.0], velocity=[0.0, 1.0])]))
    cs = full(scene, [C("proximity", "base", "red_box")])
    naive = run_constraints(scene, cs, options=PlannerOptions(predict_motion=False))
    assert naive.exit_code == EXIT_UNSATISFIED
    assert any("cart" in v for v in naive.violations)
    out = run_constraints(scene, cs)
    assert out.exit_code == EXIT_OK, out.violations
    assert out.recording.robot_distance["cart"].min() >= 0.02


@pytest.mark.slow
def test_infeasible_set_exit_3_names_the_conflict():
    scene = parse_scene(DEFAULT)
    cs = full(scene, [C("proximity", "base", "red_box"), C("proximity", "base", "red_box", "terminal", "inverted")])
    out = run_constraints(scene, cs)
    assert out.exit_code == EXIT_NO_PLAN
    j = out.to_json()
    assert j["plan"]["success"] is False and j["satisfied"] is False and "trajectory" not in j
    assert "base within 0.8 m of red_box" in j["plan"]["message"]
    assert "base at least 2.0 m from red_box" in j["plan"]["message"]
    assert {c for conflict in out.conflicts for c in conflict.constraints} == set(cs[:2])
    assert [sorted(d["expression"] for d in g) for g in j["conflicts"]] == [["active", "inverted"]]


@pytest.mark.slow
def test_touch_a_hammer_on_the_floor():
    scene = parse_scene(dict(robot="mobile_manipulator", objects=[
        dict(name="hammer_1", type="hammer", pose=[1.5, 0.5, 0.3]),
        dict(name="red_box", type="box", pose=[1.0, -1.0, 0.0])]))
    cs = full(scene, [C("contact", "gripper", "hammer_1")])
    assert C("contact", "robot", "hammer_1", "path", "inverted") not in cs
    out = run_constraints(scene, cs)
    assert out.exit_code == EXIT_OK, out.violations
    assert out.recording.gripper_distance["hammer_1"][-1] <= 0.02
    assert out.recording.gripper[-1][2] < 0.2  # the gripper went down to the floor


@pytest.mark.slow
def test_no_sim_samples_the_plan():
    scene = parse_scene(DEFAULT)
    cs = full(scene, [C("proximity", "gripper", "red_box")])
    out = run_constraints(scene, cs, simulate_motion=False)
    assert out.exit_code == EXIT_OK, out.violations
    j = out.to_json()
    _check_trajectory_json(j, scene)
    assert j["trajectory"]["t"][-1] == pytest.approx(j["plan"]["duration_s"] + 0.5, abs=1e-3)


@pytest.mark.slow
def test_html_replay_and_replanning(tmp_path):
    case = [c for c in load_cases(CASES) if c.id == "public-17"][0]  # approach a gliding box
    html = tmp_path / "replay.html"
    out = run_constraints(case.scene, list(case.constraints), html=html, replan_period=0.5)
    assert out.exit_code == EXIT_OK, out.violations
    text = html.read_text(encoding="utf-8")
    assert len(text) > 100_000 and "meshcat" in text.lower()


@pytest.mark.slow
@pytest.mark.parametrize("case", load_cases(CASES), ids=lambda c: c.id)
def test_every_dev_case_plans_and_executes_satisfied(case):
    """The issue's "done when": every expected set of the dev cases, planned, simulated, judged."""
    out = run_constraints(case.scene, list(case.constraints))
    assert out.exit_code == EXIT_OK, (out.plan.message, out.violations)
    assert out.to_json()["satisfied"] is True


@pytest.mark.slow
def test_replanning_keeps_a_receding_target_and_ends_with_the_last_plan():
    scene = parse_scene(dict(robot="mobile_manipulator", objects=[
        dict(name="red_box", type="box", pose=[2.0, 0.5, 0.0], velocity=[0.5, 0.0])]))
    out = run_constraints(scene, full(scene, [C("proximity", "base", "red_box")]), replan_period=1.0)
    assert out.exit_code == EXIT_OK, out.violations
    from drake_dcg.geometry import rect_distance
    rec = out.recording
    assert rect_distance(rec.base[-1][:2], rec.objects["red_box"][-1], (0.4, 0.4)) <= 0.8
