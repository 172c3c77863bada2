"""Constraint value type, JSON, implicit collision constraints and logical conflicts."""
import pytest

from drake_dcg.symbols import (Constraint, ConstraintFormatError, constraints_from_json, find_conflicts, stage_constraints, stages_of,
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


# -- schema 2 (SPEC 8.1, 8.2) ---------------------------------------------------
def test_schema1_constraint_is_written_without_schema2_fields():
    c = Constraint("proximity", "base", "red_box")
    assert c.to_dict() == {"relation": "proximity", "parent": "base", "child": "red_box",
                           "window": "terminal", "expression": "active"}


def test_distance_and_stage_round_trip_and_change_identity():
    d = {"relation": "proximity", "parent": "base", "child": "red_box", "window": "terminal",
         "expression": "active", "distance": 1.5, "stage": 2}
    c = Constraint.from_dict(d)
    assert c.to_dict() == d and c.bound == 1.5
    assert c != Constraint("proximity", "base", "red_box") and c.key == ("proximity", "base", "red_box", "terminal")
    assert Constraint("proximity", "base", "x", distance=0.12345).distance == 0.123  # millimetres


@pytest.mark.parametrize("bad", [{"distance": 0.01}, {"distance": 25}, {"distance": "far"}, {"stage": 0},
                                 {"stage": 7}, {"stage": 1.5}, {"relation": "orientation", "distance": 1.0}])
def test_bad_schema2_fields_are_named(bad):
    d = {"relation": "proximity", "parent": "base", "child": "red_box", **bad}
    with pytest.raises(ConstraintFormatError) as e:
        Constraint.from_dict(d, "cases[3]")
    assert "cases[3]" in str(e.value) and ("distance" in str(e.value) or "stage" in str(e.value))


def test_avoiding_keeps_one_metre_leaving_two():
    assert Constraint("proximity", "base", "x", "path", "inverted").bound == 1.0
    assert Constraint("proximity", "base", "x", "terminal", "inverted").bound == 2.0
    assert "at least 1.0 m from x all along the path" in Constraint("proximity", "base", "x", "path",
                                                                     "inverted").describe()


def test_about_a_distance_is_a_ring_not_a_conflict():
    ring = [Constraint("proximity", "base", "x", "terminal", "active", 1.75),
            Constraint("proximity", "base", "x", "terminal", "inverted", 1.25)]
    assert find_conflicts(ring) == []
    assert len(find_conflicts([Constraint("proximity", "base", "x", "terminal", "active", 1.0),
                               Constraint("proximity", "base", "x", "terminal", "inverted", 1.5)])) == 1


def test_conflicts_are_found_per_stage():
    near1 = Constraint("proximity", "base", "x", stage=1)
    far2 = Constraint("proximity", "base", "x", "terminal", "inverted", stage=2)
    assert find_conflicts([near1, far2]) == []  # near, then away: one after the other
    far1 = far2.with_stage(1)
    assert find_conflicts([near1, far1]) == [[near1, far1]]
    # a stage-less path constraint holds in every stage
    stay = Constraint("proximity", "base", "x", "path", "inverted")
    assert find_conflicts([near1, far2, stay]) == [[near1, stay]]
    assert stages_of([near1, far2, stay]) == 2 and stage_constraints([near1, far2, stay], 2) == [far2, stay]
