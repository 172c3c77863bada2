"""SPEC 9.8's symbols: holding and on, an object as the parent of proximity, the implicit
constraints that leave out what the set moves, and the `run --constraints` path that adds them."""
import argparse
import json

import pytest

from drake_dcg.cli.run import _given_constraints
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import (Constraint, ConstraintFormatError, constraints_from_json, moved_objects,
                               scene_objects_of, with_implicit_constraints)
from drake_dcg.world import WorldModel

KITCHEN = "tests/data/cases/scenes/m_kitchen.yaml"


def test_manipulation_constraints_round_trip_through_json():
    cs = [Constraint("holding", "gripper", "red_cup", "terminal", "active", stage=1),
          Constraint("holding", "gripper", "red_cup", "path", "active", stage=2),
          Constraint("on", "red_cup", "wood_table", stage=3),
          Constraint("on", "blue_block", "floor"),
          Constraint("proximity", "yellow_block", "red_box", stage=2),
          Constraint("proximity", "yellow_block", "red_box", distance=0.3)]
    data = json.loads(json.dumps([c.to_dict() for c in cs]))
    assert constraints_from_json(data) == cs
    assert data[2] == {"relation": "on", "parent": "red_cup", "child": "wood_table", "window": "terminal",
                       "expression": "active", "stage": 3}


def test_thresholds_and_words():
    assert Constraint("proximity", "yellow_block", "red_box").bound == 0.15
    assert Constraint("proximity", "yellow_block", "red_box", distance=0.3).bound == 0.3
    assert Constraint("holding", "gripper", "red_cup").describe() == "gripper holding red_cup at the end"
    assert Constraint("on", "red_cup", "floor", stage=2).describe() == "red_cup resting on the floor at the end of stage 2"
    assert "yellow_block within 0.15 m of red_box" in Constraint("proximity", "yellow_block", "red_box").describe()


@pytest.mark.parametrize("fields, words", [
    ({"relation": "on", "parent": "gripper", "child": "table"}, ["'on'", "an object's name", "'gripper'"]),
    ({"relation": "holding", "parent": "base", "child": "cup"}, ["'holding'", "gripper", "'base'"]),
    ({"relation": "on", "parent": "cup", "child": "cup"}, ["itself"]),
    ({"relation": "on", "parent": "cup", "child": "table", "window": "path"}, ["window terminal"]),
    ({"relation": "holding", "parent": "gripper", "child": "cup", "expression": "inverted"}, ["'active'"]),
    ({"relation": "proximity", "parent": "cup", "child": "floor"}, ["'floor'", "'on' only"]),
    ({"relation": "proximity", "parent": "cup", "child": "box", "window": "path"}, ["'terminal'"]),
    ({"relation": "contact", "parent": "cup", "child": "box"}, ["'contact'", "'cup'"]),
    ({"relation": "proximity", "parent": "floor", "child": "box"}, ["'floor'"]),
    ({"relation": "grasp", "parent": "gripper", "child": "box"}, ["unknown relation 'grasp'", "holding", "on"]),
])
def test_bad_manipulation_constraints_are_refused(fields, words):
    with pytest.raises(ConstraintFormatError) as e:
        Constraint.from_dict(fields, "set.json[0]")
    for w in words:
        assert w in str(e.value)
    assert "set.json[0]" in str(e.value)


def test_moved_objects_are_the_held_placed_and_object_parents():
    cs = [Constraint("holding", "gripper", "red_cup", stage=1), Constraint("on", "blue_block", "wood_table"),
          Constraint("proximity", "yellow_block", "red_box"), Constraint("proximity", "base", "black_shelf")]
    assert moved_objects(cs) == {"red_cup", "blue_block", "yellow_block"}
    assert scene_objects_of(Constraint("on", "blue_block", "floor")) == ("blue_block",)
    assert scene_objects_of(Constraint("on", "blue_block", "wood_table")) == ("blue_block", "wood_table")


def test_implicit_constraints_leave_out_what_the_set_moves_and_touches():
    scene = load_scene(KITCHEN)
    given = [Constraint("holding", "gripper", "blue_block", stage=1),
             Constraint("on", "blue_block", "black_shelf", stage=2),
             Constraint("contact", "gripper", "red_box", stage=2)]
    full = with_implicit_constraints(given, scene.names)
    implicit = {c.child for c in full if c.is_implicit_collision}
    # the support it rests on and the one it is put on keep theirs (the robot still must not hit them)
    assert implicit == set(scene.names) - {"blue_block", "red_box"}
    assert full[:3] == given
    placed = with_implicit_constraints([Constraint("holding", "gripper", "yellow_block", stage=1),
                                        Constraint("proximity", "yellow_block", "red_box", stage=2)], scene.names)
    assert {c.child for c in placed if c.is_implicit_collision} == set(scene.names) - {"yellow_block"}


def test_run_constraints_adds_the_implicit_constraints_and_accepts_the_floor(tmp_path):
    scene = load_scene(KITCHEN)
    f = tmp_path / "set.json"
    f.write_text(json.dumps([{"relation": "holding", "parent": "gripper", "child": "red_cup", "stage": 1},
                             {"relation": "on", "parent": "red_cup", "child": "floor", "stage": 2}]))
    args = argparse.Namespace(constraints=str(f), instruction=None, quiet=True, json=None)
    constraints, out = _given_constraints(args, scene, WorldModel.from_scene(scene))
    assert {c.child for c in constraints if c.is_implicit_collision} == set(scene.names) - {"red_cup"}
    assert out["constraints"][1]["child"] == "floor"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps([{"relation": "on", "parent": "green_mug", "child": "wood_table"}]))
    from drake_dcg.cli.common import CliError

    with pytest.raises(CliError, match="green_mug"):
        _given_constraints(argparse.Namespace(constraints=str(bad), instruction=None, quiet=True, json=None),
                           scene, WorldModel.from_scene(scene))
