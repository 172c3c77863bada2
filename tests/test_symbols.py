"""Constraint value type, JSON, implicit collision constraints and logical conflicts."""
import pytest

from drake_dcg.symbols import (Constraint, ConstraintFormatError, constraints_from_json, find_conflicts,
                               with_implicit_constraints)


def test_constraint_round_trips_through_json_and_is_hashable():
    c = Constraint("proximity", "base", "red_box", "terminal", "active")
    assert Constraint.from_dict(c.to_dict()) == c
    assert len({c, Constraint.from_dict(c.to_dict())}) == 1
    assert c.describe() == "base within 0.8 m of red_box at the end"


@pytest.mark.parametrize("d, msg", [
    ({"relation": "near", "parent": "base", "child": "x"}, "unknown relation 'near'"),
    ({"relation": "orientation", "parent": "gripper", "child": "x"}, "takes parent base"),
    ({"relation": "contact", "parent": "robot", "child": "x", "window": "always"}, "unknown window"),
    ({"relation": "contact", "parent": "robot"}, "'child' is missing"),
])
def test_bad_constraints_name_the_field(d, msg):
    with pytest.raises(ConstraintFormatError, match=msg):
        constraints_from_json([d], "f.json")


def test_implicit_collisions_added_except_for_touched_objects():
    touch = Constraint("contact", "gripper", "red_box", "terminal", "active")
    out = with_implicit_constraints([touch], ["red_box", "blue_crate"])
    assert out == [touch, Constraint("contact", "robot", "blue_crate", "path", "inverted")]


def test_conflicts_are_named():
    near = Constraint("proximity", "base", "a")
    far = near.inverted()
    assert find_conflicts([near, far]) == [[near, far]]
    touch = Constraint("contact", "gripper", "a")
    never = Constraint("contact", "robot", "a", "path", "inverted")
    assert find_conflicts([touch, never]) == [[touch, never]]
    assert find_conflicts([near, never]) == []


def test_a_registered_relation_becomes_a_valid_constraint():
    from drake_dcg.symbols import RELATION_PARENTS, register_relation

    with pytest.raises(ConstraintFormatError, match="unknown relation 'above'"):
        Constraint("above", "gripper", "box")
    register_relation("above", ("gripper",))
    try:
        assert Constraint("above", "gripper", "box").relation == "above"
    finally:
        del RELATION_PARENTS["above"]
