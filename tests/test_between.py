"""SPEC 9.3 between and the once window: symbols, the band, the gap conflict, judge, planner."""
from __future__ import annotations

import json

import numpy as np
import pytest

from drake_dcg.cli import main
from drake_dcg.execution import Recording, judge
from drake_dcg.place_regions import point_margins
from drake_dcg.planning import conflicts
from drake_dcg.planning.planner import plan
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import ConstraintFormatError, constraints_from_json, with_implicit_constraints
from drake_dcg.world import WorldModel

# A gate: box and cone 1.4 m apart (a 1.0 m gap) off the straight line to the chair; a narrow
# 0.3 m gap between the cone and the crate.
SCENE = dict(robot="mobile_manipulator", objects=[
    dict(name="chair", type="chair", color="red", pose=[2.5, 0.0, 3.14159]),
    dict(name="box", type="box", color="blue", size=[0.4, 0.4, 0.4], pose=[1.2, 1.2, 0.0]),
    dict(name="cone", type="cone", color="green", size=[0.3, 0.3, 0.5], pose=[1.2, 2.6, 0.0]),
    dict(name="crate", type="box", color="green", size=[0.5, 0.5, 0.5], pose=[1.2, 3.3, 0.0])])


def world():
    return WorldModel.from_scene(parse_scene(SCENE))


def between(a, b, window="terminal", expression="active", **kw):
    return C("between", "base", a, window, expression, child2=b, **kw)


def test_between_is_the_same_constraint_in_either_order_and_round_trips():
    assert between("box", "cone") == between("cone", "box")
    assert hash(between("box", "cone", "once")) == hash(between("cone", "box", "once"))
    assert len({between("box", "cone"), between("cone", "box")}) == 1
    d = between("cone", "box", "once", stage=2).to_dict()
    assert d["child2"] and d["window"] == "once" and d["stage"] == 2
    assert constraints_from_json(json.loads(json.dumps([d]))) == [between("box", "cone", "once", stage=2)]


@pytest.mark.parametrize("bad, words", [
    (dict(relation="between", parent="base", child="box"), ["child2"]),
    (dict(relation="between", parent="base", child="box", child2="box"), ["two different", "box"]),
    (dict(relation="proximity", parent="base", child="box", child2="cone"), ["only relation 'between'"]),
    (dict(relation="between", parent="base", child="box", child2="cone", window="once",
          expression="inverted"), ["once", "active"]),
    (dict(relation="between", parent="gripper", child="box", child2="cone"), ["parent base"]),
    (dict(relation="proximity", parent="base", child="box", window="sometimes"), ["once"]),
])
def test_bad_between_and_once_are_refused(bad, words):
    with pytest.raises(ConstraintFormatError) as e:
        constraints_from_json([bad])
    for w in words:
        assert w in str(e.value)


def test_band_between_centres_half_a_metre_wide_outside_both_footprints():
    w = world()
    b = between("box", "cone")
    P = np.array([[1.2, 1.9], [1.6, 1.9], [1.8, 1.9], [1.2, 1.3], [1.2, 0.9], [0.75, 2.0]])
    assert (point_margins(w, b, P) > 0).tolist() == [True, True, False, False, False, True]


def test_a_gap_narrower_than_the_robot_is_a_conflict_naming_both_objects():
    w = world()
    found = conflicts.find_plan_conflicts(w, with_implicit_constraints([between("cone", "crate")], w.names))
    assert len(found) == 1 and "cone" in found[0].reason and "crate" in found[0].reason
    assert "narrower than the robot" in found[0].reason
    assert not conflicts.find_plan_conflicts(w, with_implicit_constraints([between("box", "cone")], w.names))


def test_run_constraints_exits_3_on_a_narrow_gap(tmp_path, capsys):
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(SCENE))
    cs = tmp_path / "c.json"
    cs.write_text(json.dumps([between("cone", "crate", "once").to_dict(),
                              {"relation": "proximity", "parent": "base", "child": "chair"}]))
    out = tmp_path / "run.json"
    assert main(["run", "--scene", str(scene), "--constraints", str(cs), "--json", str(out), "-q"]) == 3
    message = json.loads(out.read_text())["plan"]["message"]
    assert "cone" in message and "crate" in message


def test_once_conflicts_when_no_position_on_the_way_satisfies_it():
    w = world()
    cs = [between("box", "cone", "once"), C("proximity", "base", "chair"),
          C("proximity", "base", "box", "path", "inverted", 2.0)]
    found = conflicts.find_plan_conflicts(w, cs, check_start=False)
    assert found and "on the way" in found[0].reason
    # A once constraint is not required at the end: with the chair alone as the goal it is fine.
    assert not conflicts.find_plan_conflicts(w, with_implicit_constraints(cs[:2], w.names))


def test_judge_once_needs_one_sample_in_the_band_of_its_stage():
    scene = parse_scene(SCENE)
    xy = [(0.0, 0.0), (1.2, 1.9), (2.0, 0.5), (1.9, 0.0)]
    n = len(xy)
    rec = Recording(t=np.arange(n) * 0.5, base=np.array([[x, y, 0.0] for x, y in xy]), gripper=np.zeros((n, 3)),
                    objects={o.name: np.tile(o.pose, (n, 1)) for o in scene.objects})
    assert judge(rec, [between("box", "cone", "once")], scene).satisfied
    assert not judge(rec, [between("box", "cone")], scene).satisfied  # not at the end
    # Staged: the pass belongs to stage 2, and the band was crossed in stage 1 only.
    staged = [C("proximity", "base", "box", stage=1), between("box", "cone", "once", stage=2)]
    assert judge(rec, staged, scene, stage_ends=[0.5, 1.5]).satisfied  # t=0.5 ends stage 1, begins stage 2
    v = judge(rec, staged, scene, stage_ends=[1.0, 1.5])
    assert v.verdicts[0].holds and not v.verdicts[1].holds and not v.satisfied


@pytest.mark.slow
def test_planner_passes_between_on_the_way_through_a_waypoint():
    w = world()
    via = between("box", "cone", "once")
    r = plan(w, with_implicit_constraints([via, C("proximity", "base", "chair")], w.names))
    assert r.success, r.message
    ix, iy = r.joint_names.index("base_x"), r.joint_names.index("base_y")
    m = point_margins(w, via, r.q[:, [ix, iy]])
    assert m.max() > 0.05 and m[-1] < 0  # through the gap, then on to the chair (not in the band)
    assert w.object("chair").footprint_distance(r.end_pose[:2]) <= 0.8


@pytest.mark.slow
def test_planner_stands_between_two_objects():
    w = world()
    b = between("box", "cone")
    r = plan(w, with_implicit_constraints([b], w.names))
    assert r.success, r.message
    assert point_margins(w, b, np.array([r.end_pose[:2]]))[0] > 0.03
