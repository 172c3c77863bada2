"""Issue 21: technicians', nurses' and developers' notation (drake_dcg.language.terse_forms), read
through the front end with the shipped model on the repository's scenes: the grounded set is what
the plain wording gives, every rewrite is reported, and notation whose meaning is not clear is
refused naming the mark. The sentences are new ones of each construction, not the probes' own."""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import notes, understand
from drake_dcg.language.errors import DistanceError, UnknownWordError
from drake_dcg.language.terse_forms import UnclearNotationError
from drake_dcg.symbols import FLOOR, START, Constraint

from helpers import avoid, explicit, face, go, grounded, hold, on, same_as, touch, world


def away(x, stage=None, d=None):
    return Constraint("proximity", "base", x, "terminal", "inverted", d, stage)


# --------------------------------------------------------------------------- stage marks

def test_an_arrow_route_is_one_stage_per_step_and_an_arrow_before_then_adds_nothing(model):
    text = "go to the fridge -> the sink -> then the orange table"
    assert explicit(model, text, "kitchen") == {go("white_fridge", 1), go("white_sink", 2), go("orange_table", 3)}
    said = notes(grounded(model, text, "kitchen"))
    assert "read '->' as 'then'" in said and "ignored: '->'" in said


@pytest.mark.parametrize("arrow", ["->", "-->", "=>", "→"])
def test_every_arrow_mark_between_bare_objects_is_then(model, arrow):
    assert same_as(model, f"red box {arrow} green box", "red box then green box") == {go("red_box", 1), go("green_box", 2)}


def test_a_motion_then_a_verb_that_stays_there_is_one_stage_as_once_you_get_there(model):
    # SPEC 9.4: "once you get to X, face it" joins X's stage; the arrow of a pair reads the same
    assert same_as(model, "drive to the blue crate -> face it", "drive to the blue crate and face it") == \
        {go("blue_crate"), face("blue_crate")}
    # in a route of three steps each arrow is a step of its own
    assert explicit(model, "go to the yellow chair -> touch it -> back to start") == \
        {go("yellow_chair", 1), touch("yellow_chair", 2), go(START, 3)}


def test_shell_and_and_a_semicolon_before_a_verb_are_then(model):
    assert explicit(model, "face the yellow chair && touch the red box") == {face("yellow_chair", 1), touch("red_box", 2)}
    assert explicit(model, "touch the green box; face the blue crate") == {touch("green_box", 1), face("blue_crate", 2)}
    # a ";" before "stop" refines the step before it (the register forms): one stage, no "then"
    g = grounded(model, "go to the red box; stop 0.5 m from it", "default")
    assert all(c.stage is None for c in g.constraint_set)
    assert away("red_box", d=0.25) in g.constraint_set


def test_an_avoidance_closing_an_arrow_route_holds_along_every_step(model):
    assert explicit(model, "red box -> green box, avoid the yellow chair") == \
        {go("red_box", 1), go("green_box", 2), avoid("yellow_chair", stage=1), avoid("yellow_chair", stage=2)}


# --------------------------------------------------------------------------- moving things (SPEC 9.8)

def test_an_arrow_from_a_graspable_thing_to_a_surface_moves_it_there(model):
    assert same_as(model, "blue block -> black shelf", "move the blue block to the black shelf", "m_kitchen") == \
        {hold("blue_block", 1), on("blue_block", "black_shelf", 2)}
    # a scene name typed with "_": the name's own word settles the table (reported)
    g = grounded(model, "green can -> wood_table", "m_kitchen")
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == \
        {hold("green_can", 1), on("green_can", "wood_table", 2)}
    assert any("wood_table" in line for line in notes(g))


def test_two_arrow_moves_separated_by_a_comma_are_done_one_after_the_other(model):
    assert explicit(model, "yellow block -> wood_table, red cup -> black shelf", "m_kitchen") == \
        {hold("yellow_block", 1), on("yellow_block", "wood_table", 2), hold("red_cup", 3), on("red_cup", "black_shelf", 4)}


def test_an_arrow_from_a_graspable_thing_to_something_that_is_no_surface_is_refused_naming_it(model):
    with pytest.raises(UnclearNotationError) as e:
        understand(model, "red cup -> yellow chair", world("m_kitchen"))
    assert "'->'" in str(e.value) and "red cup" in str(e.value) and "yellow chair" in str(e.value)


def test_an_arrow_with_nothing_on_one_side_is_refused_naming_it(model):
    for text in ("go to the red box ->", "-> the red box"):
        with pytest.raises(UnclearNotationError, match="'->'"):
            understand(model, text, world("default"))


def test_a_verbless_thing_onto_a_place_is_putting_it_there(model):
    assert explicit(model, "yellow block on the floor", "m_kitchen") == \
        {hold("yellow_block", 1), on("yellow_block", FLOOR, 2)}
    assert same_as(model, "red cup to floor next to red box", "put the red cup on the floor next to the red box",
                   "m_kitchen") == {hold("red_cup", 1), Constraint("proximity", "red_cup", "red_box", "terminal",
                                                                    "active", None, 2)}
    assert explicit(model, "blue block on top of yellow block", "m_kitchen") == \
        {hold("blue_block", 1), on("blue_block", "yellow_block", 2)}
    g = grounded(model, "blue block on yellow block", "m_kitchen")
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == \
        {hold("blue_block", 1), on("blue_block", "yellow_block", 2)}
    # (read by manipulation_language's verbless put since the merge, which reports no rewrite: known gap)


def test_a_place_that_describes_the_thing_keeps_its_go_to_meaning(model):
    # the red cup does rest on the table: a bare object phrase is "go to" it (SPEC 9.4)
    assert explicit(model, "red cup on table", "m_kitchen") == {go("red_cup")}


def test_pick_and_put_wording_still_reads_as_before(model):
    assert explicit(model, "can you pick up the can", "m_kitchen") == {hold("green_can")}
    assert explicit(model, "pick up the red cup -> put it on the black shelf", "m_kitchen") == \
        {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}
    assert explicit(model, "can you go to the red box") == {go("red_box")}


# --------------------------------------------------------------------------- abbreviations

def test_typing_abbreviations_are_the_words_they_stand_for(model):
    assert same_as(model, "goto the sink", "go to the sink", "kitchen") == {go("white_sink")}
    assert same_as(model, "touch the red chair w/ gripper", "touch the red chair with your gripper", "kitchen") == \
        {touch("red_chair")}
    assert same_as(model, "dist 1 m from the fridge", "1 m from the fridge", "kitchen") == \
        {go("white_fridge", d=1.25), away("white_fridge", d=0.75)}
    assert explicit(model, "go to the red box then back to start pos") == {go("red_box", 1), go(START, 2)}
    assert same_as(model, "touch the green obj", "touch the green object") == {touch("green_box")}
    assert same_as(model, "go to the R cone", "go to the right cone", "yard") == {go("orange_cone_2")}


def test_a_counted_bare_noun_is_that_many_objects(model):
    assert explicit(model, "avoid cone x2, goto the hammer", "yard") == \
        {avoid("orange_cone"), avoid("orange_cone_2"), go("yellow_hammer")}


def test_a_repetition_and_a_distance_without_its_unit_stay_refused_by_name(model):
    with pytest.raises(UnknownWordError, match="x2"):
        understand(model, "touch the crate x2", world("default"))
    with pytest.raises(DistanceError, match="0.5"):
        understand(model, "dist 0.5 from the fridge", world("kitchen"))


def test_an_arrow_after_moving_a_thing_gives_its_place(model):
    assert same_as(model, "move the red cup -> black shelf", "move the red cup to the black shelf", "m_kitchen") == \
        {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}


def test_a_comparison_sign_before_a_distance_is_its_words(model):
    assert same_as(model, "stay > 1 m from the yellow chair", "stay more than 1 m from the yellow chair") == \
        {Constraint("proximity", "base", "yellow_chair", "path", "inverted", 1.0)}
    assert same_as(model, "go <1.5m from the yellow chair", "go less than 1.5 m from the yellow chair") == \
        {go("yellow_chair", d=1.5)}
    # "stay < 2 m" is left as typed (refused naming the sign): its words' reading is no path requirement yet
    with pytest.raises(UnknownWordError, match="<"):
        understand(model, "go to the red box, stay < 2 m from the yellow chair", world("default"))


def test_a_scene_name_typed_as_written_picks_that_object(model):
    # "orange_cone_2": its "2" is no distance; "orange_cone" beside it is that cone, not either cone
    g = grounded(model, "avoid orange_cone and orange_cone_2, goto the hammer", "yard")
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == \
        {avoid("orange_cone"), avoid("orange_cone_2"), go("yellow_hammer")}
    assert "read 'orange_cone_2' as 'the cone on your right'" in notes(g)
    assert explicit(model, "go to orange_cone_2 -> touch it", "yard") == {go("orange_cone_2"), touch("orange_cone_2")}


def test_the_robots_point_of_view_and_a_bare_side_are_the_side_as_the_robot_sees_it(model):
    assert same_as(model, "behind blue_crate (robot pov)", "go behind the blue crate as you see it") == \
        {go("blue_crate"), Constraint("side", "base", "blue_crate", "terminal", "active", side="back", frame="viewer")}
    assert same_as(model, "left of red_box (robot pov)", "go to the left of the red box as you see it") == \
        {go("red_box"), Constraint("side", "base", "red_box", "terminal", "active", side="left", frame="viewer")}
    assert same_as(model, "go to the right of the red box from your pov",
                   "go to the right of the red box as you see it") == \
        {go("red_box"), Constraint("side", "base", "red_box", "terminal", "active", side="right", frame="viewer")}


def test_b_slash_4_is_before(model):
    g = grounded(model, "go to the red box b/4 you face the yellow chair", "default")
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {go("red_box", 1), face("yellow_chair", 2)}
    assert notes(g) == ["read 'b/4' as 'before'"]
