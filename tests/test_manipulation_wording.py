"""Issue 20's manipulation wording, as blind testers typed it, on the m_kitchen scene through the
front end with the shipped model: put verbs of other Englishes, objectless and fronted puts,
measured and second places of a put, one placement refined by a second clause, the bare type
noun of the surface the object already rests on, and the refusals that stay (never a wrong
exit 0)."""
from __future__ import annotations

from pathlib import Path

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

KITCHEN = Path(__file__).parent / "data" / "cases" / "scenes" / "m_kitchen.yaml"


@pytest.fixture(scope="module")
def kitchen():
    return WorldModel.from_scene(load_scene(KITCHEN))


def explicit(model, kitchen, text):
    g = understand(model, text, kitchen)
    assert g.question is None, g.question
    return {c for c in g.constraint_set if not c.is_implicit_collision}


def hold(x, stage=1):
    return Constraint("holding", "gripper", x, "terminal", "active", None, stage)


def on(x, y, stage=2):
    return Constraint("on", x, y, "terminal", "active", None, stage)


def near(x, y, stage=2, d=None, expression="active"):
    return Constraint("proximity", x, y, "terminal", expression, d, stage)


def side(x, y, which, stage=2):
    return Constraint("side", x, y, "terminal", "active", None, stage, side=which, frame="viewer")


@pytest.mark.parametrize("text, x, y", [
    ("take the red cup and keep it on the white counter", "red_cup", "white_counter"),      # Indian English keep
    ("Kindly keep the blue block on the shelf.", "blue_block", "black_shelf"),
    ("Take the red cup and pose it on the shelf.", "red_cup", "black_shelf"),               # French L1 poser
    ("pick up the yellow block off the floor and chuck it on the table", "yellow_block", "wood_table"),
    ("take the yellow block put on the wood table", "yellow_block", "wood_table"),          # no "and", no object
    ("take the yellow block, put on the black shelf", "yellow_block", "black_shelf"),
    ("pick the green can, keep on top of the yellow block", "green_can", "yellow_block"),
    ("red cup, put it to shelf", "red_cup", "black_shelf"),                                  # a fronted object
    ("the blue block, put on top of the yellow block", "blue_block", "yellow_block"),
    ("put the red cup to the white counter", "red_cup", "white_counter"),                    # put X to Y
    ("pick up the blue block from the wood table and put it on the black shelf", "blue_block", "black_shelf"),
])
def test_puts_of_other_englishes_and_objectless_puts_are_a_pick_up_then_on(model, kitchen, text, x, y):
    assert explicit(model, kitchen, text) == {hold(x), on(x, y)}


def test_a_put_verb_with_no_object_after_a_pick_up_is_never_the_gripper_touching_the_place(model, kitchen):
    got = explicit(model, kitchen, "take the yellow block put on the wood table")
    assert not any(c.relation == "contact" for c in got)


def test_keep_keeps_its_keep_away_meaning_where_no_object_follows(model, kitchen):
    got = explicit(model, kitchen, "go to the red box and keep away from the chair")
    assert got == {Constraint("proximity", "base", "red_box", "terminal", "active"),
                   Constraint("proximity", "base", "yellow_chair", "path", "inverted")}


def test_keep_it_side_of_an_object_is_beside_it(model, kitchen):
    assert explicit(model, kitchen, "take the blue block and keep it side of the green can") == {
        hold("blue_block"), near("blue_block", "green_can")}


@pytest.mark.parametrize("text, x, y, which", [
    ("put the red cup on the floor, at the left of the wood table.", "red_cup", "wood_table", "left"),
    ("Bring the blue block to the floor, in front from the wood table.", "blue_block", "wood_table", "front"),
])
def test_a_side_after_on_the_floor_is_the_objects_place(model, kitchen, text, x, y, which):
    assert explicit(model, kitchen, text) == {hold(x), near(x, y), side(x, y, which)}


@pytest.mark.parametrize("text, x, y", [
    ("move green can to floor by red box", "green_can", "red_box"),
    ("put the yellow block to floor, beside red box", "yellow_block", "red_box"),
])
def test_near_after_to_the_floor_is_the_objects_place(model, kitchen, text, x, y):
    assert explicit(model, kitchen, text) == {hold(x), near(x, y)}


@pytest.mark.parametrize("text, x", [
    ("put the red cup 50 cm in front of the wood table", "red_cup"),
    ("Put the cup on the floor at 50 cm before the wood table.", "red_cup"),
    ("put blue block on floor, 50 centimeter in front of wood table", "blue_block"),
])
def test_a_measured_place_of_a_put_is_the_bases_band_with_the_object_as_point(model, kitchen, text, x):
    # SPEC 8.1's band for "D in front of Y" (0.5 m +- 0.25 m) and 9.1's side, X the point (9.8)
    assert explicit(model, kitchen, text) == {
        hold(x), near(x, "wood_table", d=0.75), near(x, "wood_table", d=0.25, expression="inverted"),
        side(x, "wood_table", "front")}


def test_away_from_an_object_on_a_surface_keeps_the_on(model, kitchen):
    # "at least 20 cm away" implies no surface, so on(X, S) stays written beside it
    got = explicit(model, kitchen, "Deposit the green can on the wood table, at least 20 cm away from the red cup.")
    assert got == {hold("green_can"), on("green_can", "wood_table"),
                   near("green_can", "red_cup", d=0.2, expression="inverted")}


def test_a_measured_place_by_an_object_on_the_surface_leaves_the_on_unwritten(model, kitchen):
    got = explicit(model, kitchen, "put the blue block on the wood table 20 cm from the red cup")
    assert got == {hold("blue_block"), near("blue_block", "red_cup", d=0.45)}


def test_on_the_floor_next_to_an_object_on_a_table_is_refused_naming_both(model, kitchen):
    with pytest.raises(ValueError) as e:
        understand(model, "put the red cup on the floor next to the green can", kitchen)
    assert "green_can" in str(e.value) and "white_counter" in str(e.value) and "floor" in str(e.value)


@pytest.mark.parametrize("text, x, z", [
    ("take red cup to white counter, put near the green can", "red_cup", "green_can"),
    ("Kindly shift the blue block from wood table to the white counter, keep it side of the green can.",
     "blue_block", "green_can"),
])
def test_a_second_place_on_the_surface_just_named_refines_the_placement(model, kitchen, text, x, z):
    # one placement: near Z on the counter Z stands on (SPEC 9.8: that on() is not written)
    assert explicit(model, kitchen, text) == {hold(x), near(x, z)}


def test_then_keeps_the_two_placements_as_stages(model, kitchen):
    got = explicit(model, kitchen, "take the red cup to the white counter, then put it near the green can")
    assert got == {hold("red_cup"), on("red_cup", "white_counter"), hold("red_cup", 3), near("red_cup", "green_can", 4)}


def test_a_second_place_off_the_surface_just_named_stays_its_own_stages(model, kitchen):
    got = explicit(model, kitchen, "take the red cup to the white counter, put it near the red box")
    assert on("red_cup", "white_counter") in got and near("red_cup", "red_box", 4) in got


@pytest.mark.parametrize("text", ["put cup to table", "put the red cup to the table"])
def test_put_to_the_type_noun_of_the_surface_the_object_rests_on_is_asked(model, kitchen, text):
    # the red cup already rests on the wood table; "table" also names the white counter (type table):
    # the learner's "put X to Y" is read by the bring rule only where that picks no surface silently
    q = understand(model, text, kitchen).question
    assert q is not None
    assert {frozenset(c for c in o.constraints if c.relation == "on") for o in q.options} == {
        frozenset({on("red_cup", "wood_table")}), frozenset({on("red_cup", "white_counter")})}


def test_the_answer_to_which_table_is_used(model, kitchen):
    g = understand(model, "put the red cup to the table", kitchen, answer="2")
    assert on("red_cup", "white_counter") in g.constraint_set


def test_a_named_surface_is_not_asked(model, kitchen):
    assert explicit(model, kitchen, "put the red cup on the wood table") == {hold("red_cup"), on("red_cup", "wood_table")}
    assert explicit(model, kitchen, "put the green can to the table") == {hold("green_can"), on("green_can", "wood_table")}
    assert explicit(model, kitchen, "carry the can to the counter") == {hold("green_can"), on("green_can", "white_counter")}
    # "put X on the table" keeps SPEC 9.8's reading (tests/test_manipulation_language.py)
    assert explicit(model, kitchen, "put the red cup on the table") == {hold("red_cup"), on("red_cup", "wood_table")}


@pytest.mark.parametrize("text", [
    # on S next to Y with a name word the lexicon lacks: both readings use 'wood' (SPEC 9.6), so no
    # reading is picked silently
    "pick the yellow block from the floor and keep it on the wood table near the red cup",
    "put the red cup on the floor on the shelf",        # no second place of the floor
    "put both blocks on the shelf",                     # SPEC 9.8: a plural is refused (the gripper holds one)
    "pick the cup and the can, both put to shelf",
])
def test_unclear_or_plural_moves_are_refused_or_asked_never_answered(model, kitchen, text):
    try:
        g = understand(model, text, kitchen)
    except ValueError:
        return
    assert g.question is not None


@pytest.mark.parametrize("text, x, y", [
    ("Put the blue block on the shelf and dont touch the yellow chair.", "blue_block", "black_shelf"),
    ("put the cup on the counter and dont knock the can over", "red_cup", "white_counter"),
])
def test_dont_touch_after_a_put_is_the_implicit_constraint(model, kitchen, text, x, y):
    g = understand(model, text, kitchen)
    touched = {c.child for c in g.constraint_set if c.relation == "contact" and c.parent == "robot"
               and c.expression == "inverted"}
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {hold(x), on(x, y)}
    assert {"yellow_chair", "green_can"} & touched


def test_dont_touch_the_object_moved_is_refused(model, kitchen):
    with pytest.raises(ValueError, match="red_cup"):
        understand(model, "put the red cup on the shelf and don't touch the red cup", kitchen)


def test_a_gapped_put_after_and_is_its_own_pick_up_and_put(model, kitchen):
    got = explicit(model, kitchen, "Pose the cup on the shelf and the can on the wood table.")
    assert got == {hold("red_cup"), on("red_cup", "black_shelf"), hold("green_can", 3), on("green_can", "wood_table", 4)}


@pytest.mark.parametrize("text, x, y", [
    ("red cup on floor", "red_cup", "floor"),
    ("yellow_block on blue_block", "yellow_block", "blue_block"),
    ("blue block on top of yellow block pls", "blue_block", "yellow_block"),
])
def test_an_object_on_a_surface_it_is_not_on_with_no_verb_is_a_put(model, kitchen, text, x, y):
    assert explicit(model, kitchen, text) == {hold(x), on(x, y)}


def test_an_object_on_the_surface_it_rests_on_with_no_verb_is_going_to_it(model, kitchen):
    assert explicit(model, kitchen, "the red cup on the table") == {
        Constraint("proximity", "base", "red_cup", "terminal", "active")}


def test_half_a_metre_distance_from_is_the_band_of_half_a_metre(model, kitchen):
    got = explicit(model, kitchen, "Kindly place the blue block on the floor, half metre distance from the table.")
    assert got == {hold("blue_block"), near("blue_block", "wood_table", d=0.75),
                   near("blue_block", "wood_table", d=0.25, expression="inverted")}


@pytest.mark.parametrize("text, part", [
    ("Deposit the yellow block on the shelf, at the left side.", "at the left side"),
    ("put the yellow block on the table in the middle of it", "in the middle of it"),
])
def test_a_part_of_the_surface_is_refused_naming_the_part(model, kitchen, text, part):
    # never on() with the part dropped (SPEC 9.6): the part is named
    with pytest.raises(ValueError, match=part):
        understand(model, text, kitchen)


def test_the_left_side_of_an_object_on_the_surface_is_beside_it(model, kitchen):
    got = explicit(model, kitchen, "put the blue block on the table on the left side of the red cup")
    assert got == {hold("blue_block"), near("blue_block", "red_cup"), side("blue_block", "red_cup", "left")}


def test_first_and_also_only_order_the_stages(model, kitchen):
    got = explicit(model, kitchen, "First bring the yellow block to the shelf, then the blue block also to the shelf.")
    assert got == {hold("yellow_block"), on("yellow_block", "black_shelf"), hold("blue_block", 3),
                   on("blue_block", "black_shelf", 4)}


def test_a_fronted_object_in_a_later_clause_is_its_puts_object(model, kitchen):
    got = explicit(model, kitchen, "go to wood table, pick up blue block, put it on shelf, then yellow block also put on shelf")
    assert {hold("blue_block", 2), on("blue_block", "black_shelf", 3), hold("yellow_block", 4),
            on("yellow_block", "black_shelf", 5)} <= got


def test_an_apposition_names_the_place_again(model, kitchen):
    assert explicit(model, kitchen, "chuck the yellow block on the counter, the white one") == {
        hold("yellow_block"), on("yellow_block", "white_counter")}


def test_after_that_is_a_stage_marker(model, kitchen):
    got = explicit(model, kitchen, "bring the green can to the orange table and after that bring the red cup to "
                                   "the white counter")
    assert got == {hold("green_can"), on("green_can", "wood_table"), hold("red_cup", 3), on("red_cup", "white_counter", 4)}


def test_taking_an_object_of_the_floor_is_off_it(model, kitchen):
    assert explicit(model, kitchen, "take the little yellow cube of the floor and put it on the white counter") == {
        hold("yellow_block"), on("yellow_block", "white_counter")}


def test_dont_touch_a_landmark_placed_by_is_its_implicit_constraint(model, kitchen):
    g = understand(model, "take the cup off the table and put it on the floor near the red box. dont bump the box", kitchen)
    assert Constraint("contact", "robot", "red_box", "path", "inverted") in g.constraint_set
    assert near("red_cup", "red_box") in g.constraint_set


def test_bring_to_a_surface_with_a_second_place_is_asked_never_dropped(model, kitchen):
    # SPEC 9.7: "to the orange table next to the red cup" is the table by the cup, or by the cup on its
    # surface; before, the second place was dropped with exit 0
    q = understand(model, "move the green can to the orange table next to the red cup", kitchen).question
    assert q is not None
    sets = {frozenset(c for c in o.constraints if not c.is_implicit_collision) for o in q.options}
    assert frozenset({hold("green_can"), near("green_can", "red_cup")}) in sets


def test_on_the_floor_side_of_an_object_is_beside_it(model, kitchen):
    assert explicit(model, kitchen, "Take the red cup and place it on the floor side of the red box.") == {
        hold("red_cup"), near("red_cup", "red_box")}


@pytest.mark.parametrize("text, goal", [
    ("yellow_block to floor near red_box", near("yellow_block", "red_box")),
    ("red cup to white counter", on("red_cup", "white_counter")),
])
def test_a_verbless_object_to_a_place_is_moving_it(model, kitchen, text, goal):
    x = goal.parent
    assert explicit(model, kitchen, text) == {hold(x), goal}


def test_dont_go_bumping_is_not_touching(model, kitchen):
    assert explicit(model, kitchen, "grab the yellow block, dont go bumping the chair") == {
        Constraint("holding", "gripper", "yellow_block", "terminal", "active")}
