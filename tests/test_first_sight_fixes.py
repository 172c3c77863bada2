"""Wrong exit-0 answers the session-3 first-sight probes showed (SPEC 9.6: nothing dropped), fixed.

- "stay about D from X" was read as near X AND at least D from X all along the path (a conflict,
  the "about" band of SPEC 8.1 where 9.6 says stay / keep replaces it): now at least D only;
- "put X on the left side of Y" put X on Y, the side dropped: beside Y (SPEC 9.1's "left of Y"),
  and for a table or shelf, whose "left side" may be a part of its top, refused naming it.
"""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.inference.manipulation_language import ManipulationError
from drake_dcg.language.errors import InstructionError
from drake_dcg.symbols import Constraint

from helpers import world


def explicit(model, text, path):
    g = understand(model, text, world(path))
    assert g.question is None
    return {c for c in g.constraint_set if not c.is_implicit_collision}, g


@pytest.mark.parametrize("hedge", ["about", "approx", "approximately", "roughly"])
def test_stay_about_a_distance_is_a_path_requirement_only(model, hedge):
    got, g = explicit(model, f"stay {hedge} 2 ft from the big box", "sdf/scenes/living.yaml")
    assert got == {Constraint("proximity", "base", "big_box", "path", "inverted", 0.61)}
    assert hedge in g.extra["ignored"]


def test_stay_about_beside_a_goal(model):
    got, _ = explicit(model, "go to the couch and keep roughly 1 m from the big box", "sdf/scenes/living.yaml")
    assert got == {Constraint("proximity", "base", "blue_couch", "terminal", "active"),
                   Constraint("proximity", "base", "big_box", "path", "inverted", 1.0)}


@pytest.mark.parametrize("text", ["put the red cup on the left side of the red box",
                                  "put the red cup on the floor on the left side of the red box"])
def test_on_the_left_side_of_an_object_is_beside_it(model, text):
    got, _ = explicit(model, text, "tests/data/cases/scenes/m_kitchen.yaml")
    plain, _ = explicit(model, "put the red cup left of the red box", "tests/data/cases/scenes/m_kitchen.yaml")
    assert got == plain
    assert not any(c.relation == "on" and c.child2 is None and c.parent == "red_cup" and c.child == "red_box"
                   for c in got)


@pytest.mark.parametrize("text", ["put the red cup on the left side of the wood table",
                                  "put red cup in the table's left side"])
def test_a_side_of_a_table_top_is_refused_naming_it(model, text):
    with pytest.raises(ManipulationError, match="part of"):
        understand(model, text, world("tests/data/cases/scenes/m_kitchen.yaml"))


# -- round 3, session 4's first sight ------------------------------------------------------------

@pytest.mark.parametrize("text", ["drive between red box and blue crate and stop there",
                                  "pass between the red box and the blue crate and stay there"])
def test_a_closing_stop_after_passing_between_makes_it_the_end(model, text):
    # the stop was skipped as adding nothing, leaving SPEC 9.3's once window: the robot drove
    # through the gap and went on, where the person said to stop there
    cs, _ = explicit(model, text, "sdf/scenes/default.yaml")
    assert cs == {Constraint("between", "base", "blue_crate", "terminal", "active", child2="red_box")} or \
        cs == {Constraint("between", "base", "red_box", "terminal", "active", child2="blue_crate")}


def test_a_closing_stop_after_going_past_is_not_skipped(model):
    # "stop there" after a place passed on the way says no place to stop: refused, not dropped
    with pytest.raises(InstructionError, match="stop"):
        explicit(model, "go past the red box and stop there", "sdf/scenes/default.yaml")
    cs, _ = explicit(model, "go to the blue crate via the red box and stop there", "sdf/scenes/default.yaml")
    assert Constraint("proximity", "base", "blue_crate", "terminal", "active") in cs


@pytest.mark.parametrize("text", ["red box to the shelf", "go to the red box to the shelf",
                                  "the red box to the yellow chair"])
def test_one_motion_with_two_destinations_is_refused(model, text):
    # "X to Y" was read as "go to X to Y", near both at the end, at exit 0, where the person meant
    # to carry X to Y (fresh probe chef-02, "blue block to the shelf. go")
    with pytest.raises(InstructionError, match="two destinations"):
        explicit(model, text, "tests/data/cases/scenes/m_kitchen.yaml")


def test_two_destinations_in_turn_or_together_stand(model):
    cs, _ = explicit(model, "go to the red box then to the shelf", "tests/data/cases/scenes/m_kitchen.yaml")
    assert {c.child for c in cs} == {"red_box", "black_shelf"}


@pytest.mark.parametrize("text", ["go behind the yellow chair to the shelf",
                                  "behind the yellow block to the shelf, dont go near the red box"])
def test_a_place_then_a_bare_to_is_two_destinations(model, text):
    # the kitchen call "behind!" before "yellow block to the shelf" was read as behind the block AND
    # near the shelf at exit 0 (fresh probe chef-10, round 3 session 4); a place then a bare "to"
    # is refused as two destinations
    with pytest.raises(InstructionError, match="two destinations"):
        explicit(model, text, "tests/data/cases/scenes/m_kitchen.yaml")


def test_the_kitchen_call_behind_is_no_place(model):
    # chef-10 itself: "behind!" is now a kitchen call (language.colloquial_forms), ignored and said
    cs, _ = explicit(model, "behind! yellow block to the shelf, dont go near the red box",
                     "tests/data/cases/scenes/m_kitchen.yaml")
    assert {(c.relation, c.parent, c.child) for c in cs} >= {("holding", "gripper", "yellow_block"),
                                                            ("on", "yellow_block", "black_shelf")}
    assert not any(c.relation == "side" for c in cs)


def test_a_way_or_a_part_before_to_is_no_second_destination(model):
    cs, _ = explicit(model, "touch the red box with your gripper", "tests/data/cases/scenes/m_kitchen.yaml")
    assert {c.child for c in cs} == {"red_box"}
    cs, _ = explicit(model, "go to the red box with your base", "tests/data/cases/scenes/m_kitchen.yaml")
    assert {c.child for c in cs} == {"red_box"}
