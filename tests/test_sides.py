"""SPEC 9.1 sides and 9.2 start: the wedge, its frames, the symbols, conflicts, judge, planner, plots."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from drake_dcg.execution import Recording, judge
from drake_dcg.place_regions import point_margins, side_axes
from drake_dcg.planning import conflicts
from drake_dcg.planning.planner import plan
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import ConstraintFormatError, constraints_from_json, find_conflicts, with_implicit_constraints
from drake_dcg.world import WorldModel

# A chair at (2, 0) facing the robot (its front is -x, its back +x); a box up and to the left.
SCENE = dict(robot="mobile_manipulator", objects=[
    dict(name="chair", type="chair", color="red", size=[0.5, 0.5, 0.9], pose=[2.0, 0.0, math.pi]),
    dict(name="box", type="box", color="blue", size=[0.4, 0.4, 0.4], pose=[1.5, 1.8, 0.0])])


def world():
    return WorldModel.from_scene(parse_scene(SCENE))


def side(child, which, frame, window="terminal", expression="active", **kw):
    return C("side", "base", child, window, expression, side=which, frame=frame, **kw)


# -- symbols ---------------------------------------------------------------------------------

def test_side_round_trips_through_json_with_its_fields():
    cs = [side("chair", "back", "object"), side("box", "left", "viewer", "once"),
          C("proximity", "base", "start", "path", "active", 0.3)]
    data = json.loads(json.dumps([c.to_dict() for c in cs]))
    assert data[0]["side"] == "back" and data[0]["frame"] == "object"
    assert constraints_from_json(data) == cs
    # Round-1 constraints keep their schema-1 form: no new keys appear.
    assert set(C("proximity", "base", "box").to_dict()) == {"relation", "parent", "child", "window", "expression"}


@pytest.mark.parametrize("bad, words", [
    (dict(relation="side", parent="base", child="box", frame="viewer"), ["side", "front, back"]),
    (dict(relation="side", parent="base", child="box", side="up", frame="viewer"), ["'up'"]),
    (dict(relation="side", parent="base", child="box", side="left", frame="mine"), ["frame", "object, viewer"]),
    (dict(relation="side", parent="base", child="box", side="left", frame="viewer", window="path",
          expression="inverted"), ["inverted side", "terminal"]),
    (dict(relation="side", parent="base", child="box", side="left", frame="viewer", window="once",
          expression="inverted"), ["once", "active"]),
    (dict(relation="proximity", parent="base", child="box", side="left"), ["only relation 'side'"]),
    (dict(relation="side", parent="base", child="start", side="left", frame="viewer"), ["start", "proximity"]),
    (dict(relation="side", parent="base", child="box", side=3, frame="viewer"), ["'side' must be a string"]),
])
def test_bad_side_constraints_are_refused_naming_the_field(bad, words):
    with pytest.raises(ConstraintFormatError) as e:
        constraints_from_json([bad], "c.json")
    assert "c.json[0]" in str(e.value)
    for w in words:
        assert w in str(e.value)


# -- the wedge ----------------------------------------------------------------------------------

def test_wedge_is_beyond_the_face_within_45_degrees_of_its_corners():
    w = world()
    back = side("chair", "back", "object")  # the chair faces -x: its back is +x, beyond x = 2.25
    P = np.array([[2.2, 0.0], [2.3, 0.0], [2.5, 0.45], [2.5, 0.55], [2.5, -0.49], [1.0, 0.0]])
    inside = point_margins(w, back, P) > 0
    assert inside.tolist() == [False, True, True, False, True, False]
    # A point on a diagonal belongs to no side.
    corner_diag = np.array([[2.45, 0.45]])
    for s in ("back", "left", "right", "front"):
        assert not point_margins(w, side("chair", s, "object"), corner_diag)[0] > 1e-9


def test_viewer_frame_is_as_the_robot_sees_the_object_from_the_start():
    w = world()
    # From the start (0, 0) the box at (1.5, 1.8) is seen along u = (0.64, 0.77): its far side is back.
    ax = side_axes(w.object("box"), "back", "viewer", w.start_xy)
    assert np.allclose(ax.a, np.array([1.5, 1.8]) / math.hypot(1.5, 1.8))
    far = np.array([1.5, 1.8]) + 0.6 * ax.a
    near = np.array([1.5, 1.8]) - 0.6 * ax.a
    left = np.array([1.5, 1.8]) + 0.6 * np.array([-ax.a[1], ax.a[0]])
    assert point_margins(w, side("box", "back", "viewer"), far[None])[0] > 0
    assert point_margins(w, side("box", "front", "viewer"), near[None])[0] > 0
    assert point_margins(w, side("box", "left", "viewer"), left[None])[0] > 0
    assert point_margins(w, side("box", "right", "viewer"), left[None])[0] < 0
    # The chair faces the robot: its own left is the robot's right as it looks at it.
    chair_left = np.array([[2.0, -0.6]])
    assert point_margins(w, side("chair", "left", "object"), chair_left)[0] > 0
    assert point_margins(w, side("chair", "right", "viewer"), chair_left)[0] > 0


def test_two_sides_of_one_frame_conflict_and_an_inverted_side_is_its_complement():
    front, left = side("chair", "front", "object"), side("chair", "left", "object")
    assert find_conflicts([front, left]) == [[front, left]]
    assert find_conflicts([front, side("chair", "left", "viewer")]) == []  # another frame may overlap
    assert find_conflicts([front, side("chair", "front", "object", expression="inverted")])
    assert find_conflicts([front, side("chair", "back", "object", expression="inverted")]) == []
    w = world()
    P = np.array([[1.4, 0.0], [2.6, 0.0]])
    a = point_margins(w, front, P)
    assert np.allclose(point_margins(w, side("chair", "front", "object", expression="inverted"), P), -a)


def test_conflicts_find_a_side_wedge_outside_the_workspace():
    w = WorldModel.from_scene(parse_scene(dict(SCENE, workspace=[-3, 2.3, -3, 3])))
    cs = with_implicit_constraints([side("chair", "back", "object"), C("proximity", "base", "chair")], w.names)
    found = conflicts.find_plan_conflicts(w, cs)
    assert found and "no base position" in found[0].reason


# -- judge --------------------------------------------------------------------------------------

def _recording(xy, scene):
    n = len(xy)
    base = np.array([[x, y, 0.0] for x, y in xy])
    return Recording(t=np.arange(n) * 0.5, base=base, gripper=np.zeros((n, 3)),
                     objects={o.name: np.tile(o.pose, (n, 1)) for o in scene.objects})


def test_judge_reads_sides_and_the_start():
    scene = parse_scene(SCENE)
    rec = _recording([(0.0, 0.0), (1.5, -0.8), (2.6, 0.1)], scene)
    assert judge(rec, [side("chair", "back", "object")], scene).satisfied
    assert not judge(rec, [side("chair", "front", "object")], scene).satisfied
    assert judge(rec, [side("chair", "front", "object", "once")], scene).satisfied  # it started there
    # once: some sample in the wedge (the chair faces -x: its own left is -y, where the robot passed).
    assert judge(rec, [side("chair", "left", "object", "once")], scene).satisfied
    assert not judge(rec, [side("chair", "right", "object", "once")], scene).satisfied
    v = judge(rec, [side("chair", "left", "object")], scene)
    assert not v.satisfied and "own left side" in v.violations[0]
    back_home = C("proximity", "base", "start")
    assert not judge(rec, [back_home], scene).satisfied
    assert judge(_recording([(0.0, 0.0), (1.0, 0.0), (0.3, 0.2)], scene), [back_home], scene).satisfied


# -- planner ------------------------------------------------------------------------------------

@pytest.mark.slow
def test_planner_reaches_the_wedge_behind_a_fronted_object_and_past_a_viewer_side():
    w = world()
    behind = side("chair", "back", "object")
    r = plan(w, with_implicit_constraints([behind, C("proximity", "base", "chair")], w.names))
    assert r.success, r.message
    assert point_margins(w, behind, np.array([r.end_pose[:2]]))[0] > 0.05
    # Passing left of the box (once, as seen from the start) on the way to the chair.
    past = side("box", "left", "viewer", "once")
    r = plan(w, with_implicit_constraints([past, C("proximity", "base", "chair")], w.names))
    assert r.success, r.message
    ix, iy = r.joint_names.index("base_x"), r.joint_names.index("base_y")
    m = point_margins(w, past, r.q[:, [ix, iy]])
    assert m.max() > 0.05 and m[-1] < 0  # in the wedge on the way, not at the end


@pytest.mark.slow
def test_staged_return_to_the_start_is_measured_from_where_the_instruction_began():
    w = world()
    cs = [C("proximity", "base", "box", stage=1), C("proximity", "base", "start", stage=2)]
    r = plan(w, with_implicit_constraints(cs, w.names))
    assert r.success, r.message
    assert math.hypot(*r.end_pose[:2]) <= 0.8
    ix, iy = r.joint_names.index("base_x"), r.joint_names.index("base_y")
    assert max(math.hypot(x, y) for x, y in r.q[:, [ix, iy]]) > 1.0  # it did go away first


def test_plot_draws_the_wedge_as_the_goal_region(tmp_path):
    from drake_dcg.regions import base_region_mask

    w = world()
    xs, ys = np.linspace(0, 4, 81), np.linspace(-2, 2, 81)
    mask = base_region_mask(w, [side("chair", "back", "object")], "terminal", xs, ys)
    X, Y = np.meshgrid(xs, ys)
    assert mask.any() and (X[mask] > 2.25 - 1e-6).all() and not mask[X < 2.2].any()
    from drake_dcg.viz import plot_run

    out = plot_run(parse_scene(SCENE), [side("chair", "back", "object"), side("box", "left", "viewer", "once")],
                   None, tmp_path / "p.png")
    assert out.stat().st_size > 1000
