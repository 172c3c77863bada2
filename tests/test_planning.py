"""Planning: conflicts, prediction, relations' SPEC measures, and the planner on real scenes."""
from __future__ import annotations

import math
import time

import numpy as np
import pytest

from drake_dcg.planning import conflicts, prediction
from drake_dcg.planning import relations as rel
from drake_dcg.planning.planner import PlannerOptions, plan
from drake_dcg.scene.schema import SceneError, parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import with_implicit_constraints
from drake_dcg.world import WorldModel

DEFAULT = dict(robot="mobile_manipulator", objects=[
    dict(name="red_box", type="box", color="red", size=[0.4, 0.4, 0.4], pose=[2.0, 1.0, 0.0]),
    dict(name="blue_crate", type="box", color="blue", size=[0.6, 0.5, 0.5], pose=[2.0, -0.2, 0.0]),
    dict(name="green_box", type="box", color="green", pose=[0.6, -2.2, 0.0]),
    dict(name="yellow_chair", type="chair", color="yellow", pose=[-1.6, 1.3, 0.0])])


def world_of(data) -> WorldModel:
    return WorldModel.from_scene(parse_scene(data))


def full(world, cs):
    return with_implicit_constraints(cs, world.names)


# -- conflicts -------------------------------------------------------------------------

def test_logic_conflict_is_named():
    w = world_of(DEFAULT)
    found = conflicts.find_plan_conflicts(w, full(w, [C("proximity", "base", "red_box"),
                                                      C("proximity", "base", "red_box", "terminal", "inverted")]))
    assert len(found) == 1
    assert set(found[0].constraints) == {C("proximity", "base", "red_box"),
                                         C("proximity", "base", "red_box", "terminal", "inverted")}


def test_path_window_broken_at_start():
    w = world_of(DEFAULT)  # the robot starts 1.7 m from blue_crate
    two_m = C("proximity", "base", "blue_crate", "path", "inverted", 2.0)
    found = conflicts.find_plan_conflicts(w, [C("proximity", "base", "red_box"), two_m])
    assert [f.constraints for f in found] == [(two_m,)]
    assert "already broken at the start" in found[0].reason and "within 2.0 m" in found[0].reason
    # Schema 2 (SPEC 8.1): staying away without a distance keeps 1.0 m, which 1.7 m satisfies.
    assert not conflicts.find_plan_conflicts(w, [C("proximity", "base", "red_box"),
                                                 C("proximity", "base", "blue_crate", "path", "inverted")])


def test_two_distant_targets_conflict_minimal_core():
    w = world_of(DEFAULT)  # green_box and yellow_chair are about 3.5 m apart
    cs = full(w, [C("proximity", "base", "green_box"), C("proximity", "base", "yellow_chair"),
                  C("orientation", "base", "red_box")])
    found = conflicts.find_plan_conflicts(w, cs)
    assert len(found) == 1
    assert set(found[0].constraints) == {C("proximity", "base", "green_box"), C("proximity", "base", "yellow_chair")}


def test_object_outside_workspace_is_refused_with_the_scene():
    data = dict(DEFAULT, workspace=[-3, 3, -3, 3])
    data["objects"] = DEFAULT["objects"] + [dict(name="far_cone", type="cone", pose=[5.0, 0.0, 0.0])]
    with pytest.raises(SceneError, match="far_cone.*outside the workspace"):
        world_of(data)


def test_feasible_sets_have_no_conflicts():
    w = world_of(DEFAULT)
    for cs in ([C("proximity", "base", "red_box"), C("proximity", "base", "blue_crate")],
               [C("proximity", "base", "red_box"), C("half_plane_x", "base", "red_box", "terminal", "inverted")],
               [C("orientation", "base", "red_box"), C("proximity", "base", "yellow_chair", "terminal", "inverted")]):
        assert conflicts.find_plan_conflicts(w, full(w, cs)) == []


def test_unknown_child_is_a_typed_error():
    w = world_of(DEFAULT)
    with pytest.raises(conflicts.PlanningInputError, match="purple_cone"):
        conflicts.find_plan_conflicts(w, [C("proximity", "base", "purple_cone")])


# -- prediction --------------------------------------------------------------------------

def test_constant_velocity_until_contact():
    w = world_of(dict(robot="mobile_manipulator", objects=[
        dict(name="cart", type="box", pose=[2.0, 0.0, 0.0], velocity=[0.5, 0.0]),
        dict(name="wall", type="box", size=[0.4, 3.0, 1.0], pose=[4.0, 0.0, 0.0])]))
    assert prediction.moving_names(w) == ("cart",)
    x1 = prediction.predict_pose(w, "cart", 1.0)[0]
    assert x1 == pytest.approx(2.5)
    # The cart meets the wall when its front (x + 0.2) reaches the wall's back (3.8): t = 3.2 s.
    ts = prediction.stop_time(w, "cart")
    assert 3.0 <= ts <= 3.25
    assert prediction.predict_pose(w, "cart", 10.0)[0] == pytest.approx(2.0 + 0.5 * ts)
    assert prediction.predict_world(w, 10.0).object("cart").velocity == (0.0, 0.0)


def test_settle_duration_fixed_point():
    # A solver whose duration is 1 + T/2 settles at T = 2.
    result, T = prediction.settle_duration(lambda T: (T, 1.0 + T / 2.0), 0.0, tol_s=1e-3, max_iter=30)
    assert T == pytest.approx(2.0, abs=1e-2)


# -- SPEC measures -------------------------------------------------------------------------

def test_spec_margins_follow_section_4():
    w = world_of(DEFAULT)
    box = w.object("red_box")  # footprint x in [1.8, 2.2], y in [0.8, 1.2]
    m = rel.spec_margin(C("proximity", "base", "red_box"), base=(1.0, 1.0, 0.0), gripper=(0, 0, 0), obj=box)
    assert m == pytest.approx(0.0)
    assert rel.holds(C("proximity", "base", "red_box"), m)
    m = rel.spec_margin(C("half_plane_x", "base", "red_box"), base=(1.0, 1.0, 0.0), gripper=(0, 0, 0), obj=box)
    assert m == pytest.approx(-1.0) and not rel.holds(C("half_plane_x", "base", "red_box"), m)
    m = rel.spec_margin(C("orientation", "base", "red_box"), base=(1.0, 1.0, math.radians(10)), gripper=(0, 0, 0),
                        obj=box)
    assert m == pytest.approx(5.0)
    m = rel.spec_margin(C("proximity", "gripper", "red_box"), base=(0, 0, 0), gripper=(2.0, 1.0, 0.45), obj=box)
    assert m == pytest.approx(0.05)
    c = C("contact", "robot", "red_box", "path", "inverted")
    assert rel.spec_margin(c, base=(0, 0, 0), gripper=(0, 0, 0), obj=box, robot_distance=0.015) < 0
    assert math.isnan(rel.spec_margin(c, base=(0, 0, 0), gripper=(0, 0, 0), obj=box))
    assert not rel.holds(c, float("nan"))


def test_margins_sit_inside_spec_thresholds():
    m = rel.Margins()
    assert m.near_base_m < 0.8 and m.far_base_m > 2.0 and m.near_gripper_m < 0.10
    assert m.contact_upper_m < 0.02 and m.collision_m > 0.02
    assert m.orientation_active_deg < 15 and m.orientation_inverted_deg > 165


# -- the planner ----------------------------------------------------------------------------

def _final_base(result):
    return result.q[-1][:3]


@pytest.mark.slow
def test_plan_near_two_boxes_collision_free():
    w = world_of(DEFAULT)
    cs = full(w, [C("proximity", "base", "red_box"), C("proximity", "base", "blue_crate")])
    r = plan(w, cs)
    assert r.success, r.message
    x, y, _ = _final_base(r)
    assert w.object("red_box").footprint_distance((x, y)) <= 0.8
    assert w.object("blue_crate").footprint_distance((x, y)) <= 0.8
    # The dense check (SPEC thresholds, 300 samples) saw every collision constraint hold.
    assert all(m >= 0 for name, m in r.check.items() if "never touching" in name)
    assert 0 < r.duration_s < 10 and r.solve_s < 5
    assert r.to_json()["success"] is True and "message" not in r.to_json()
    # Velocity limits hold along the trajectory (base <= 1.0 m/s).
    v = np.array([np.asarray(r.trajectory.EvalDerivative(t, 1)).ravel() for t in
                  np.linspace(r.trajectory.start_time(), r.trajectory.end_time(), 100)])
    assert np.abs(v[:, :2]).max() <= 1.0 + 1e-3 and np.abs(v[:, 2]).max() <= 1.5 + 1e-3


@pytest.mark.slow
def test_path_window_detours_around_avoided_object():
    # The straight line from the start to box_1 passes within 0.2 m of the cone.
    w = world_of(dict(robot="mobile_manipulator", robot_pose=[-2.2, 0.0, 0.0], objects=[
        dict(name="cone_1", type="cone", pose=[0.0, 0.2, 0.0]),
        dict(name="box_1", type="box", pose=[2.6, 0.0, 0.0])]))
    # A stated distance (SPEC 8.1) replaces the 1.0 m default: "stay at least 2 m from the cone".
    cs = full(w, [C("proximity", "base", "box_1"), C("proximity", "base", "cone_1", "path", "inverted", 2.0)])
    r = plan(w, cs)
    assert r.success, r.message
    cone = w.object("cone_1")
    ds = [cone.footprint_distance(q[:2]) for q in r.q]
    assert min(ds) >= 2.0
    assert w.object("box_1").footprint_distance(r.q[-1][:2]) <= 0.8


@pytest.mark.slow
def test_youbot_reaches_the_same_goal():
    w = world_of(dict(DEFAULT, robot="youbot"))
    cs = full(w, [C("proximity", "base", "red_box"), C("proximity", "base", "blue_crate")])
    r = plan(w, cs)
    assert r.success, r.message
    assert "base_x" in r.joint_names and len(r.joint_names) == r.q.shape[1]
    x, y, _ = _final_base(r)
    assert w.object("red_box").footprint_distance((x, y)) <= 0.8


@pytest.mark.slow
def test_half_plane_and_orientation_goal():
    w = world_of(DEFAULT)
    cs = full(w, [C("proximity", "base", "yellow_chair"), C("half_plane_y", "base", "yellow_chair", "terminal",
                                                          "inverted"), C("orientation", "base", "yellow_chair")])
    r = plan(w, cs)
    assert r.success, r.message
    chair = w.object("yellow_chair")
    x, y, yaw = _final_base(r)
    assert chair.in_frame((x, y))[1] < 0
    from drake_dcg.geometry import angle_to
    assert math.degrees(angle_to((x, y, yaw), chair.center)) <= 15


@pytest.mark.slow
def test_infeasible_set_returns_named_conflict_without_solving():
    w = world_of(DEFAULT)
    r = plan(w, full(w, [C("proximity", "base", "green_box"), C("proximity", "base", "yellow_chair")]))
    assert not r.success and r.trajectory is None
    assert "green_box" in r.message and "yellow_chair" in r.message
    assert r.conflicts and r.to_json()["message"] == r.message


@pytest.mark.slow
def test_moving_obstacle_timing_is_planned():
    w = world_of(dict(robot="mobile_manipulator", objects=[
        dict(name="red_box", type="box", pose=[3.0, 0.0, 0.0]),
        dict(name="cart", type="box", pose=[1.5, -2.5, 0.0], velocity=[0.0, 1.0])]))
    cs = full(w, [C("proximity", "base", "red_box")])
    r = plan(w, cs)
    assert r.success, r.message
    # At every sampled time, the base stays clear of where the cart is then.
    for t, q in zip(r.t, r.q):
        cart = prediction.predict_world(w, float(t)).object("cart")
        assert cart.footprint_distance(q[:2]) >= 0.31  # half the base width
    naive = plan(w, cs, options=PlannerOptions(predict_motion=False))
    assert naive.success
    hits = [prediction.predict_world(w, float(t)).object("cart").footprint_distance(q[:2])
            for t, q in zip(naive.t, naive.q)]
    assert min(hits) < 0.31  # the plan that ignores motion drives into the cart's path in time


# -- giving up: counts decide, the clock is a safety net ------------------------------------

# A cart drives across; facing it is encoded at a predicted time, so the plan takes several
# rounds (a free solve, then one with the duration fixed), with a budget check between them.
CART = dict(robot="mobile_manipulator", objects=[
    dict(name="red_box", type="box", pose=[3.0, 0.0, 0.0]),
    dict(name="cart", type="box", pose=[1.5, -2.5, 0.0], velocity=[0.0, 0.4])])


def _fast_clock(monkeypatch, factor: float) -> None:
    """time.perf_counter running `factor` times fast: a loaded machine as the planner sees it."""
    real = time.perf_counter
    start = real()
    monkeypatch.setattr(time, "perf_counter", lambda: start + factor * (real() - start))


def test_verdict_does_not_depend_on_the_clock(monkeypatch):
    w = world_of(CART)
    cs = full(w, [C("proximity", "base", "red_box"), C("orientation", "base", "cart")])
    calm = plan(w, cs)
    assert calm.success, calm.message
    _fast_clock(monkeypatch, 10.0)  # every second looks like ten (before: 10 s budget = 1 s here)
    busy = plan(w, cs)
    assert busy.success, busy.message
    assert busy.duration_s == calm.duration_s and busy.predicted_at_s == calm.predicted_at_s
    np.testing.assert_array_equal(busy.q, calm.q)  # the same motion, not only the same verdict


def test_work_budget_and_clock_safety_net_say_why(monkeypatch):
    w = world_of(CART)
    cs = full(w, [C("proximity", "base", "red_box"), C("orientation", "base", "cart")])
    r = plan(w, cs, options=PlannerOptions(max_solves=3))
    assert not r.success and "planner's work budget of 3" in r.message, r.message
    _fast_clock(monkeypatch, 1e5)  # the safety net trips at the first check
    r = plan(w, full(w, [C("proximity", "base", "red_box")]))
    assert not r.success
    assert "planning time budget of 300 s spent (a wall-clock safety net" in r.message, r.message


def test_set_already_holding_at_start_stays_put():
    w = world_of(DEFAULT)  # the gripper starts > 1 m from the yellow chair
    r = plan(w, full(w, [C("proximity", "gripper", "yellow_chair", "terminal", "inverted")]))
    assert r.success, r.message
    assert np.abs(r.q - r.q[0]).max() < 1e-9 and r.duration_s == pytest.approx(0.5)


@pytest.mark.slow
def test_base_turns_the_short_way_round():
    # Facing almost -x at the start, the chair behind-left: the short turn is under 1 rad.
    w = world_of(dict(robot="mobile_manipulator", robot_pose=[0.0, 0.0, 3.0], objects=[
        dict(name="chair", type="chair", pose=[-2.0, -0.6, 0.0])]))
    r = plan(w, full(w, [C("orientation", "base", "chair")]))
    assert r.success, r.message
    assert abs(r.q[-1][2] - r.q[0][2]) < 1.0


def test_relation_without_encoding_fails_by_name():
    from drake_dcg import symbols
    symbols.register_relation("test_above", ("base",))
    try:
        w = world_of(DEFAULT)
        r = plan(w, [C("test_above", "base", "red_box")])
        assert not r.success and "test_above" in r.message
    finally:
        symbols.RELATION_PARENTS.pop("test_above", None)
