"""Schema 2 in planning and execution: stated distances, stages (SPEC 8.2), alternatives (8.3),
replanning from the measured state, and the planner's messages."""
from __future__ import annotations

import numpy as np
import pytest

from drake_dcg.execution import EXIT_NO_PLAN, EXIT_OK, Recording, judge, run_constraints
from drake_dcg.planning import conflicts
from drake_dcg.planning import relations as rel
from drake_dcg.planning.planner import PlannerOptions, _readable, plan
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import with_implicit_constraints
from drake_dcg.systems import ConstraintSpec
from drake_dcg.world import WorldModel

DEFAULT = dict(robot="mobile_manipulator", objects=[
    dict(name="red_box", type="box", color="red", size=[0.4, 0.4, 0.4], pose=[2.0, 1.0, 0.0]),
    dict(name="blue_crate", type="box", color="blue", size=[0.6, 0.5, 0.5], pose=[2.0, -0.2, 0.0]),
    dict(name="green_box", type="box", color="green", pose=[0.6, -2.2, 0.0]),
    dict(name="yellow_chair", type="chair", color="yellow", pose=[-1.6, 1.3, 0.0])])


def full(names, cs):
    return with_implicit_constraints(cs, names)


# -- distances (SPEC 8.1) ------------------------------------------------------------------

def test_planning_radius_sits_strictly_inside_every_bound():
    m = rel.Margins()
    cases = [C("proximity", "base", "x"), C("proximity", "base", "x", "terminal", "inverted"),
             C("proximity", "base", "x", "path", "inverted"), C("proximity", "base", "x", "terminal", "active", 1.5),
             C("proximity", "base", "x", "path", "inverted", 2.5), C("proximity", "base", "x", "terminal", "active", 0.1),
             C("proximity", "gripper", "x"), C("proximity", "gripper", "x", "terminal", "active", 0.3),
             C("proximity", "gripper", "x", "terminal", "inverted", 0.5)]
    for c in cases:
        r = m.proximity_radius(c)
        assert (r < c.bound) if c.expression == "active" else (r > c.bound), c
        assert r > 0
    # The defaults are the round-1 margins; avoiding along the path (1.0 m) is planned at 1.15 m.
    assert m.proximity_radius(cases[0]) == pytest.approx(0.65)
    assert m.proximity_radius(cases[1]) == pytest.approx(2.15)
    assert m.proximity_radius(cases[2]) == pytest.approx(1.15)


def test_a_narrow_ring_keeps_room_between_its_planning_radii():
    m = rel.Margins()
    ring = [C("proximity", "base", "x", "terminal", "active", 1.1), C("proximity", "base", "x", "terminal", "inverted", 1.0)]
    radii = m.proximity_radii(ring)
    assert 1.0 < radii[ring[1]] < radii[ring[0]] < 1.1


@pytest.mark.slow
def test_a_stated_distance_is_planned_inside_it():
    w = WorldModel.from_scene(parse_scene(DEFAULT))
    c = C("proximity", "base", "green_box", "terminal", "active", 1.5)
    ring = C("proximity", "base", "green_box", "terminal", "inverted", 1.0)
    r = plan(w, full(w.names, [c, ring]))
    assert r.success, r.message
    d = w.object("green_box").footprint_distance(np.array(r.end_pose[:2]))
    assert 1.0 < d < 1.5


# -- stages: conflicts (SPEC 8.2) -------------------------------------------------------------

def test_a_path_constraint_broken_where_its_stage_begins_is_a_conflict():
    w = WorldModel.from_scene(parse_scene(DEFAULT))
    away = C("proximity", "base", "red_box", "path", "inverted", stage=2)
    cs = full(w.names, [C("proximity", "base", "red_box", stage=1), C("proximity", "base", "green_box", stage=2), away])
    found = conflicts.find_staged_conflicts(w, cs)
    assert len(found) == 1 and found[0].stage == 2 and away in found[0].constraints
    assert str(found[0]).startswith("stage 2: the path constraint is already broken where stage 2 begins")
    r = plan(w, cs)
    assert not r.success and "stage 2" in r.message and r.conflicts


def test_opposites_in_different_stages_are_no_conflict_but_in_one_stage_are():
    w = WorldModel.from_scene(parse_scene(DEFAULT))
    near1, far2 = C("proximity", "base", "red_box", stage=1), C("proximity", "base", "red_box", "terminal", "inverted", stage=2)
    assert conflicts.find_staged_conflicts(w, full(w.names, [near1, far2])) == []
    near2 = C("proximity", "base", "red_box", stage=2)
    found = conflicts.find_staged_conflicts(w, full(w.names, [C("orientation", "base", "green_box", stage=1), near2, far2]))
    assert [f.stage for f in found] == [2] and set(found[0].constraints) == {near2, far2}


# -- stages: the judge -------------------------------------------------------------------------

def _box_scene():
    return parse_scene(dict(robot="mobile_manipulator", objects=[
        dict(name="red_box", type="box", pose=[2.0, 0.0, 0.0]), dict(name="blue_box", type="box", pose=[-2.0, 0.0, 0.0])]))


def _recording(xs, t_step=0.5):
    n = len(xs)
    base = np.array([[x, 0.0, 0.0] for x in xs])
    return Recording(t=np.arange(n) * t_step, base=base, gripper=np.zeros((n, 3)),
                     objects={"red_box": np.tile([2.0, 0.0, 0.0], (n, 1)), "blue_box": np.tile([-2.0, 0.0, 0.0], (n, 1))})


def test_each_stage_is_judged_at_its_own_end():
    scene = _box_scene()
    near_red, near_blue = C("proximity", "base", "red_box", stage=1), C("proximity", "base", "blue_box", stage=2)
    rec = _recording([0.0, 1.0, 1.5, 0.5, -0.5, -1.5, -1.5])   # near red at t=1.0, near blue at the end
    assert judge(rec, [near_red, near_blue], scene, stage_ends=[1.0, 3.0]).satisfied
    # Judged at the wrong time (t_1 = 2.0 s, the base at 0.0 m), stage 1 fails.
    j = judge(rec, [near_red, near_blue], scene, stage_ends=[2.5, 3.0])
    assert [v.holds for v in j.verdicts] == [False, True]
    with pytest.raises(ValueError, match="2 stage ends"):
        judge(rec, [near_red, near_blue], scene)


def test_a_path_constraint_holds_only_over_its_stage():
    scene = _box_scene()
    rec = _recording([0.0, 1.0, 1.5, 1.2, 0.5, -0.5, -1.5, -1.5])
    # Keeping 0.5 m from red_box in stage 2 only: being 0.3 m from it during stage 1 is fine.
    cs = [C("proximity", "base", "red_box", stage=1), C("proximity", "base", "blue_box", stage=2),
          C("proximity", "base", "red_box", "path", "inverted", 0.5, stage=2)]
    assert judge(rec, cs, scene, stage_ends=[1.5, 3.5]).satisfied
    # Stage 2 beginning at t=1.0 (0.3 m from red_box) breaks it where it begins.
    j = judge(rec, cs, scene, stage_ends=[1.0, 3.5])
    assert [v.holds for v in j.verdicts] == [True, True, False] and j.verdicts[2].at_s == 1.0
    rec.stage_ends = [1.5, 3.5]
    assert rec.to_json()["stage_ends"] == [1.5, 3.5]


def test_a_single_stage_recording_writes_no_stage_ends_and_measures_its_motion():
    rec = _recording([0.0, 1.0, 1.5, 1.5, 1.5])
    assert "stage_ends" not in rec.to_json()
    assert rec.motion_s == pytest.approx(1.0) and rec.path_length_m == pytest.approx(1.5)


# -- messages, specs ---------------------------------------------------------------------------

def test_failure_names_carry_no_raw_solver_numbers():
    raw = ("base within 0.8 m of red_box at the end [proximity(base, red_box, terminal, active)][0]: "
           "0.000000 <= 110.900000 <= 0.422500")
    assert _readable(raw) == "base within 0.8 m of red_box at the end [proximity(base, red_box, terminal, active)]"


def test_constraint_spec_holds_stages_and_alternatives():
    a = (C("proximity", "base", "red_box", stage=1), C("orientation", "base", "blue_box", stage=2))
    b = (C("proximity", "base", "blue_box"),)
    spec = ConstraintSpec.of([], "go", alternatives=[a, b, a])
    assert spec.constraints == a and spec.sets == (a, b) and spec.stages == 2
    assert ConstraintSpec.of(b).sets == (b,) and ConstraintSpec().sets == ()


# -- planning and running staged and alternative sets ----------------------------------------

@pytest.mark.slow
def test_moving_obstacle_failure_names_it_and_when():
    from drake_dcg.planning.planner import _blocking_obstacle

    scene = parse_scene(dict(robot="mobile_manipulator", objects=[
        dict(name="red_box", type="box", pose=[3.0, 0.0, 0.0]),
        dict(name="cart", type="box", pose=[1.5, -4.5, 0.0], velocity=[0.0, 3.0])]))
    w = WorldModel.from_scene(scene)
    text = _blocking_obstacle(w, full(w.names, [C("proximity", "base", "red_box")]), PlannerOptions(), None, None)
    assert text is not None and text.startswith("moving cart crosses the motion at t=") and "<=" not in text


@pytest.mark.slow
def test_three_stages_plan_simulate_and_hold_at_each_stage_end():
    scene = parse_scene(DEFAULT)
    cs = full(scene.names, [C("proximity", "base", "red_box", stage=1), C("orientation", "base", "yellow_chair", stage=2),
                            C("proximity", "base", "green_box", stage=3)])
    out = run_constraints(scene, cs)
    assert out.exit_code == EXIT_OK, out.violations
    j = out.to_json()
    ends = j["trajectory"]["stage_ends"]
    assert len(ends) == 3 and ends[0] < ends[1] < ends[2] == j["trajectory"]["t"][-1]
    assert [s["stage"] for s in j["plan"]["stages"]] == [1, 2, 3]
    # Stage 1's goal held at t_1 and no longer at the end (the robot went on to the green box).
    rec = out.recording
    k1 = int(np.argmin(np.abs(rec.t - ends[0])))
    red = scene.object("red_box")
    assert WorldModel.from_scene(scene).object("red_box").footprint_distance(rec.base[k1][:2]) <= 0.8
    assert WorldModel.from_scene(scene).object(red.name).footprint_distance(rec.base[-1][:2]) > 0.8


@pytest.mark.slow
def test_alternatives_execute_the_shortest_and_report_every_outcome():
    # far_box's alternative cannot be planned: near it at the end, yet 3 m from it all along the path.
    data = dict(DEFAULT, objects=DEFAULT["objects"] + [dict(name="far_box", type="box", pose=[5.0, 5.0, 0.0])])
    scene = parse_scene(data)
    alts = [full(scene.names, [C("proximity", "base", n)]) for n in ("green_box", "far_box", "yellow_chair")]
    alts[1] = alts[1] + [C("proximity", "base", "far_box", "path", "inverted", 3.0)]
    out = run_constraints(scene, [], alternatives=alts, simulate_motion=False, workers=1)
    assert out.exit_code == EXIT_OK
    j = out.to_json()
    plans = j["alternative_plans"]
    assert [p["planned"] for p in plans] == [True, False, True]
    assert "far_box" in plans[1]["message"]
    shortest = min((p for p in plans if p["planned"]), key=lambda p: p["duration_s"])
    assert j["chosen"] == shortest["index"] and out.constraints == tuple(alts[j["chosen"]])
    none = run_constraints(scene, [], alternatives=[alts[1], full(scene.names, [C("proximity", "base", "green_box"),
                                                                             C("proximity", "base", "yellow_chair")])],
                           simulate_motion=False, workers=1)
    assert none.exit_code == EXIT_NO_PLAN and none.chosen is None
    assert "alternative 1" in none.plan.message and "alternative 2" in none.plan.message


@pytest.mark.slow
def test_face_two_boxes_finds_the_pose_where_both_hold():
    w = WorldModel.from_scene(parse_scene(DEFAULT))
    cs = full(w.names, [C("orientation", "base", "red_box"), C("orientation", "base", "green_box")])
    r = plan(w, cs)
    assert r.success, r.message
    for name in ("red_box", "green_box"):
        m = rel.spec_margin(C("orientation", "base", name), base=r.end_pose, gripper=r.end_gripper, obj=w.object(name))
        assert m >= 0


@pytest.mark.slow
def test_a_replan_starts_at_the_measured_velocity():
    w = WorldModel.from_scene(parse_scene(DEFAULT))
    first = plan(w, full(w.names, [C("proximity", "base", "red_box")]))
    q, v = first.positions(0.8), np.asarray(first.trajectory.EvalDerivative(0.8, 1)).ravel()
    assert np.linalg.norm(v[:2]) > 0.3
    r = plan(w, full(w.names, [C("proximity", "base", "green_box")]), q_start=q, v_start=v)
    assert r.success, r.message
    v0 = np.asarray(r.trajectory.EvalDerivative(r.trajectory.start_time(), 1)).ravel()
    assert np.abs(v0 - v).max() < 1e-3


@pytest.mark.slow
def test_replanning_often_still_ends_the_motion():
    scene = parse_scene(dict(robot="mobile_manipulator", objects=[dict(name="red_box", type="box", pose=[1.6, 0.0, 0.0])]))
    cs = full(scene.names, [C("proximity", "base", "red_box")])
    out = run_constraints(scene, cs, replan_period=0.1)
    assert out.exit_code == EXIT_OK, out.violations
    # The motion ends about when the first plan said (not at the simulation's cap), replans counted.
    assert out.recording.t[-1] <= out.plan.duration_s + 1.5
    j = out.to_json()
    assert j["replans"] >= 1 and 0 < j["motion_s"] <= out.plan.duration_s + 0.5
