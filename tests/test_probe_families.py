"""The families blind probes 10-12 showed refused although a user expects them to work
(drake_dcg.language.probe_forms, drake_dcg.inference.manipulation_forms), each with the
shipped model through the front end: terse manipulation wording, the floor as a place, the
start as a stage, Spanish-style "after", run-on and gapped manipulation stages, full stops
between sentences, emoji; and the refusals that keep an exit 0 from meaning something else."""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.inference.manipulation_language import ManipulationError
from drake_dcg.language.errors import DroppedPhraseError
from drake_dcg.symbols import FLOOR, START, Constraint

from helpers import hold, on, world


def explicit(model, text, scene="m_kitchen"):
    g = understand(model, text, world(scene)).answered()
    return {c for c in g.constraint_set if not c.is_implicit_collision}


def near(x, y, stage=None, parent=None):
    return Constraint("proximity", parent or x, y if parent is None else x, "terminal", "active", None, stage)


def base_near(x, stage=None):
    return Constraint("proximity", "base", x, "terminal", "active", None, stage)


# 1. article-less manipulation (SPEC 8.4: a missing article changes nothing)
@pytest.mark.parametrize("text, expected", [
    ("get red cup", {hold("red_cup")}),
    ("get bottle", None),  # m_kitchen has no bottle: checked below in the kitchen scene
    ("put blue block on yellow block", {hold("blue_block", 1), on("blue_block", "yellow_block", 2)}),
    ("PUT RED CUP ON SHELF", {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}),
    ("move red cup to counter", {hold("red_cup", 1), on("red_cup", "white_counter", 2)}),
    ("get cup. put cup on shelf", {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}),
    ("get yellow block, drop it on table", {hold("yellow_block", 1), on("yellow_block", "wood_table", 2)}),
])
def test_article_less_manipulation(model, text, expected):
    if expected is None:
        assert explicit(model, text, "kitchen") == {hold("green_bottle")}
    else:
        assert explicit(model, text) == expected


def test_article_less_pick_of_what_cannot_be_picked_names_why(model):
    with pytest.raises(ManipulationError) as e:
        understand(model, "get red box", world("m_kitchen"))
    assert e.value.kind == "not-graspable" and "0.40 m wide" in str(e.value)


def test_article_less_motion_keeps_its_meaning(model):
    assert explicit(model, "get next to red box") == {base_near("red_box")}


# 2. the floor as a surface (SPEC 9.8 reserves it), also as typed without an article
def test_put_on_floor(model):
    assert explicit(model, "put blue block on floor") == {hold("blue_block", 1), on("blue_block", FLOOR, 2)}


def test_on_the_floor_next_to_an_object_on_the_floor_is_next_to_it(model):
    want = {hold("green_can", 1), near("green_can", "red_box", 2)}
    assert explicit(model, "put green can on floor next to red box") == want
    assert explicit(model, "put the can on the floor next to the red box") == want


def test_on_the_floor_next_to_an_object_on_a_table_is_refused(model):
    with pytest.raises(ManipulationError) as e:
        understand(model, "put green can on floor next to blue block", world("m_kitchen"))
    assert "floor" in str(e.value) and "wood_table" in str(e.value)


# 4. the start as a stage (SPEC 9.2), the verb carried over (8.2)
@pytest.mark.parametrize("text", ["go to the red box then back here", "go to red box, then back to start",
                                  "go to the red box, then back where you were"])
def test_back_as_a_stage(model, text):
    assert explicit(model, text, "default") == {base_near("red_box", 1), base_near(START, 2)}


# 5. Spanish-style sequencing: "after" as "then"
def test_after_as_then(model):
    assert explicit(model, "go to the table orange and after touch the bottle", "kitchen") == {
        base_near("orange_table", 1), Constraint("contact", "gripper", "green_bottle", "terminal", "active", None, 2)}
    assert explicit(model, "first go to the sink, after to the fridge, and at the end return to the red box",
                    "kitchen") == {base_near("white_sink", 1), base_near("white_fridge", 2), base_near("red_box", 3)}


def test_after_that_and_after_ing_keep_their_meaning(model):
    assert explicit(model, "go to the sink and after that the fridge", "kitchen") == {
        base_near("white_sink", 1), base_near("white_fridge", 2)}
    assert explicit(model, "after touching the red box, go to the sink", "kitchen") == {
        Constraint("contact", "gripper", "red_box", "terminal", "active", None, 1), base_near("white_sink", 2)}


# 6. leave it = put; the verb gapped; put with the held object implied; run-on requests
def test_take_and_leave_it_next_to(model):
    assert explicit(model, "take the hammer and leave it next to the barrel", "yard") == {
        hold("yellow_hammer", 1), near("yellow_hammer", "blue_barrel", 2)}


def test_gapped_put_verb(model):
    assert explicit(model, "put the cup on the shelf then the can on the table") == {
        hold("red_cup", 1), on("red_cup", "black_shelf", 2), hold("green_can", 3), on("green_can", "wood_table", 4)}
    assert explicit(model, "put blue block on shelf then yellow block on shelf") == {
        hold("blue_block", 1), on("blue_block", "black_shelf", 2), hold("yellow_block", 3),
        on("yellow_block", "black_shelf", 4)}


def test_put_with_the_held_object_implied_in_a_run_on_request(model):
    assert explicit(model, "get cup, put on counter, get can, put on table") == {
        hold("red_cup", 1), on("red_cup", "white_counter", 2), hold("green_can", 3), on("green_can", "wood_table", 4)}


# 7. emoji add no goal and are listed as ignored
def test_emoji_ignored_and_reported(model):
    g = understand(model, "go to the red box 🙏", world("default")).answered()
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {base_near("red_box")}
    assert "🙏" in g.extra["ignored"]


# 10. full stops between sentences change nothing (SPEC 8.4): one goal of three verb phrases
def test_three_sentences_one_goal(model):
    got = explicit(model, "go 1m from chair. face it. touch it", "default")
    assert Constraint("orientation", "base", "yellow_chair", "terminal", "active") in got
    assert Constraint("contact", "gripper", "yellow_chair", "terminal", "active") in got
    assert all(c.stage is None for c in got)


# never exit 0 with another meaning
def test_a_second_place_after_on_asks_which_reading_and_never_answers_one_alone(model):
    """SPEC 9.7: "on table next to block" attaches to the verb or to the table; exit 0 with either
    would drop the other: a question (inference.questions, the attachment's two readings)."""
    g = understand(model, "put cup on table next to block", world("m_kitchen"))
    assert g.question is not None and g.question.kind == "attachment"
    assert "on the table next to the block" in g.question.text
    with pytest.raises(ValueError) as e:
        g.answered()
    assert "on the table" in str(e.value) and "next to the block" in str(e.value)


def avoid(x, stage=None):
    return Constraint("proximity", "base", x, "path", "inverted", None, stage)


def test_a_trailing_avoidance_holds_along_every_stage(model):
    assert explicit(model, "get can avoid chair") == {hold("green_can"), avoid("yellow_chair")}
    assert explicit(model, "put the yellow block on the table but do not go near the chair") == {
        hold("yellow_block", 1), on("yellow_block", "wood_table", 2), avoid("yellow_chair", 1),
        avoid("yellow_chair", 2)}


@pytest.mark.parametrize("text", ["get the can while touching the chair", "take the cup off the table while touching the chair"])
def test_a_manipulation_answer_never_drops_an_object(model, text):
    with pytest.raises(DroppedPhraseError) as e:
        understand(model, text, world("m_kitchen")).answered()
    assert "chair" in str(e.value)


# 9. "the thing on the table": the objects resting on that surface (SPEC 9.8's rests_on), asked if several
def test_the_thing_on_the_counter_is_what_rests_on_it(model):
    assert explicit(model, "take the thing on the counter and put it on the shelf") == {
        hold("green_can", 1), on("green_can", "black_shelf", 2)}
    assert explicit(model, "take the block on the floor") == {hold("yellow_block")}


def test_the_thing_on_the_table_asks_among_what_rests_on_it(model):
    g = understand(model, "take the thing on the table and put it on the shelf", world("m_kitchen"))
    assert g.question is not None
    options = {frozenset(c for c in o.constraints if not c.is_implicit_collision) for o in g.question.options}
    assert options == {frozenset({hold("red_cup", 1), on("red_cup", "black_shelf", 2)}),
                       frozenset({hold("blue_block", 1), on("blue_block", "black_shelf", 2)})}


def test_take_x_on_a_surface_x_does_not_rest_on_still_puts_it_there(model):
    assert explicit(model, "take the cup on the shelf") == {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}


def test_go_get_is_one_verb_phrase(model):
    assert explicit(model, "go get the hammer", "yard") == {hold("yellow_hammer")}


# SPEC 9.4's learners' forms the Spanish L1 probes (blind11) showed
def side_c(x, which, frame, parent="base"):
    return Constraint("side", parent, x, "terminal", "active", None, None, side=which, frame=frame)


@pytest.mark.parametrize("text, scene, expected", [
    ("put you in front of the green box and look it", "default", {
        base_near("green_box"), side_c("green_box", "front", "viewer"),
        Constraint("orientation", "base", "green_box", "terminal", "active")}),
    ("put you at the right of the table orange", "kitchen", {base_near("orange_table"),
                                                            side_c("orange_table", "right", "viewer")}),
    ("keep away of the ball and go to the sofa", "living", None),
    ("go to behind of the crate purple", "yard", {base_near("purple_crate"), side_c("purple_crate", "back", "viewer")}),
    ("first go to the cone of the left, after to the cone of the right", "yard",
     {base_near("orange_cone", 1), base_near("orange_cone_2", 2)}),
    ("go to the counter black but not pass near of the chair red", "kitchen",
     {base_near("black_counter"), Constraint("proximity", "base", "red_chair", "path", "inverted")}),
    ("put the yellow block over the blue block", "m_kitchen", {hold("yellow_block", 1),
                                                              on("yellow_block", "blue_block", 2)}),
    ("pick the block blue and leave it over the box red", "m_kitchen", {hold("blue_block", 1),
                                                                       on("blue_block", "red_box", 2)}),
])
def test_learners_forms(model, text, scene, expected):
    got = explicit(model, text, scene)
    if expected is None:  # "away of" is "away from": the same set as the plain wording
        expected = explicit(model, "keep away from the ball and go to the sofa", scene)
    assert got == expected


def test_without_and_a_base_verb_is_without_its_ing_form(model):
    assert explicit(model, "go to the red box without touch the blue crate", "default") == {base_near("red_box")}


def test_a_second_place_after_on_a_surface_is_not_answered_with_one_of_its_readings(model):
    """SPEC 9.7: "on the counter next to the tin" is on the counter that is next to the tin, or
    next to the tin on its surface; the sets differ, so exit 0 with either would drop the other
    (first sight of the round-3 british probe): asked, typed with articles as without."""
    for text in ("grab the blue block and put it on the counter next to the can",
                 "put the blue block on the counter next to the can"):
        g = understand(model, text, world("m_kitchen"))
        assert g.question is not None, text
        sets = {frozenset(c for c in o.constraints if not c.is_implicit_collision) for o in g.question.options}
        assert sets == {frozenset({hold("blue_block", 1), near("blue_block", "green_can", 2)}),
                        frozenset({hold("blue_block", 1), on("blue_block", "white_counter", 2)})}
    assert explicit(model, "put the blue block on the counter") == {hold("blue_block", 1), on("blue_block", "white_counter", 2)}


def test_a_part_of_a_surface_as_a_place_to_put_is_refused_not_read_as_its_far_side(model):
    """'move the cup to the other end of the table' meant on the table; read as the base's 'far
    side' it set the cup on the floor behind the table, exit 0 (first sight, british probe)."""
    for text in ("move the cup to the other end of the table", "put the block at the edge of the shelf"):
        with pytest.raises(ManipulationError, match="part of"):
            explicit(model, text)
    assert explicit(model, "go to the other end of the table") != set()  # the base may go there


def test_a_place_on_an_object_for_the_robot_itself_is_refused(model):
    """'The yellow block please on the counter ...' (the block on the floor) went near the block and
    near the counter, exit 0 (first sight, german probe): the base never stands on an object."""
    from drake_dcg.inference.nothing_dropped import PlaceOnObjectError

    with pytest.raises(PlaceOnObjectError, match="on the counter"):
        explicit(model, "The yellow block please on the counter next to the green can.")
    assert explicit(model, "go to the cup on the table") == {base_near("red_cup")}  # describes the cup
    # issue 20 (manipulation_language._verbless_put): a verbless "X on Y" with X an object the
    # robot can pick up that does not rest on Y is putting it there, never the base on the counter
    assert explicit(model, "the yellow block on the counter") == {hold("yellow_block", 1),
                                                                 on("yellow_block", "white_counter", 2)}
    assert explicit(model, "put the red cup on the shelf") == {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}


def test_stay_with_a_side_is_refused_not_answered_with_mixed_windows(model):
    """'stay at the left of the red box' grounded to near the box all along the path AND its left
    side at the end, exit 0 (first sight, spanish probe): neither reading; one verb phrase only."""
    from drake_dcg.inference.nothing_dropped import MixedWindowsError

    with pytest.raises(MixedWindowsError, match="go to the left of the red box"):
        explicit(model, "stay to the left of the red box", scene="r2_default")
    with pytest.raises(MixedWindowsError, match="go behind the blue crate"):
        explicit(model, "stay behind the blue crate", scene="r2_default")
    kept = explicit(model, "go behind the blue crate while staying near it", scene="r2_default")
    assert {c.relation for c in kept} >= {"side", "proximity"}
