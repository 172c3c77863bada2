"""SPEC 9.8's phrases through the front end with the shipped model: each phrase family, the
refusals and their messages, pronouns across the pick and the put, "block" / "cube" in scenes
with and without blocks; and the manipulation rows of shared/cases/round3.jsonl."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from drake_dcg.cases import load_cases
from drake_dcg.inference import load_model
from drake_dcg.inference.evaluate import evaluate
from drake_dcg.inference.front_end import understand
from drake_dcg.inference.manipulation_language import ManipulationError
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import FLOOR, Constraint
from drake_dcg.world import WorldModel

SCENES = Path(__file__).parent / "data" / "cases" / "scenes"
ROUND3 = Path(__file__).parent / "data" / "cases" / "round3.jsonl"


@pytest.fixture(scope="module")
def model():
    return load_model(Path(os.environ.get("DRAKE_DCG_TEST_MODEL") or default_model_dir()))


def world(name):
    return WorldModel.from_scene(load_scene(SCENES / f"{name}.yaml"))


def explicit(model, text, scene="m_kitchen"):
    g = understand(model, text, world(scene))
    return {c for c in g.constraint_set if not c.is_implicit_collision}


def refusal(model, text, scene="m_kitchen") -> ManipulationError:
    with pytest.raises(ManipulationError) as e:
        understand(model, text, world(scene))
    return e.value


def hold(x, stage=None, window="terminal"):
    return Constraint("holding", "gripper", x, window, "active", None, stage)


def on(x, y, stage=None):
    return Constraint("on", x, y, "terminal", "active", None, stage)


def near(x, y, stage=None):
    return Constraint("proximity", x, y, "terminal", "active", None, stage)


def side(x, y, which, frame, stage=None):
    return Constraint("side", x, y, "terminal", "active", None, stage, side=which, frame=frame)


def test_round3_manipulation_cases_pass(model):
    cases = [c for c in load_cases(ROUND3) if "manipulation" in (c.raw.get("features") or [])]
    assert len(cases) == 9
    result = evaluate(model, cases)
    assert [r["id"] for r in result["cases"] if not r["correct"]] == []


@pytest.mark.parametrize("verb", ["pick up", "grab", "take", "lift", "get", "fetch", "grasp", "hold"])
def test_pick_up_verbs_end_with_holding(model, verb):
    assert explicit(model, f"{verb} the green can") == {hold("green_can")}


def test_pick_up_forms(model):
    assert explicit(model, "pick the red cup up") == {hold("red_cup")}
    assert explicit(model, "can you pick up the can") == {hold("green_can")}  # "can you" stays a request
    assert explicit(model, "take the blue block off the table") == {hold("blue_block")}


@pytest.mark.parametrize("words", ["put", "place", "set", "drop", "stack", "stick", "pop", "set down"])
def test_put_verbs_pick_up_first_then_on(model, words):
    assert explicit(model, f"{words} the red cup on the shelf") == {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}


def test_on_top_of_onto_and_the_floor(model):
    assert explicit(model, "put the red cup on top of the blue block") == {hold("red_cup", 1),
                                                                           on("red_cup", "blue_block", 2)}
    assert explicit(model, "put the mug onto the rack") == {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}
    assert explicit(model, "put the red cup on the floor") == {hold("red_cup", 1), on("red_cup", FLOOR, 2)}


def test_leave_on_is_a_put_only_for_an_object_that_can_be_picked_up(model):
    assert explicit(model, "leave the red cup on the shelf") == {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}
    # section 5's "leave X" (go away from it) is unchanged
    assert explicit(model, "leave the red cup") == {Constraint("proximity", "base", "red_cup", "terminal", "inverted")}


def test_put_down_where_it_was_or_where_the_robot_went_else_the_floor(model):
    assert explicit(model, "put the red cup down") == {hold("red_cup", 1), on("red_cup", "wood_table", 2)}
    assert explicit(model, "pick up the blue block, then go to the counter, then put it down") == {
        hold("blue_block", 1), hold("blue_block", 2, "path"),
        Constraint("proximity", "base", "white_counter", "terminal", "active", None, 2),
        on("blue_block", "white_counter", 3)}
    assert explicit(model, "pick up the blue block, then go to the barrel, then drop it", "m_pantry") == {
        hold("blue_block", 1), hold("blue_block", 2, "path"),
        Constraint("proximity", "base", "black_barrel", "terminal", "active", None, 2), on("blue_block", FLOOR, 3)}


def test_put_down_with_nothing_held_exits_2(model):
    for text in ("drop it", "let go", "put it down"):
        e = refusal(model, text)
        assert "nothing is held" in str(e)


def test_next_to_near_by(model):
    for prep in ("next to", "near", "by", "beside"):
        assert explicit(model, f"put the red cup {prep} the red box") == {hold("red_cup", 1), near("red_cup", "red_box", 2)}


def test_sides_of_a_placed_object_in_91_frames(model):
    assert explicit(model, "put the red cup behind the red box") == {
        hold("red_cup", 1), near("red_cup", "red_box", 2), side("red_cup", "red_box", "back", "viewer", 2)}
    # a chair is fronted: its back is its own
    assert explicit(model, "put the red cup behind the chair") == {
        hold("red_cup", 1), near("red_cup", "yellow_chair", 2), side("red_cup", "yellow_chair", "back", "object", 2)}
    assert explicit(model, "place the can to the right of the red box") == {
        hold("green_can", 1), near("green_can", "red_box", 2), side("green_can", "red_box", "right", "viewer", 2)}


def test_between(model):
    assert explicit(model, "put the red cup between the red box and the yellow chair") == {
        hold("red_cup", 1), Constraint("between", "red_cup", "red_box", "terminal", "active", None, 2,
                                       child2="yellow_chair")}


def test_bring_to_a_surface_is_on_else_next_to(model):
    assert explicit(model, "bring the green can to the table") == {hold("green_can", 1), on("green_can", "wood_table", 2)}
    assert explicit(model, "carry the can to the counter") == {hold("green_can", 1), on("green_can", "white_counter", 2)}
    assert explicit(model, "take the red cup to the chair") == {hold("red_cup", 1), near("red_cup", "yellow_chair", 2)}
    assert explicit(model, "move the yellow block to the left of the red box") == {
        hold("yellow_block", 1), near("yellow_block", "red_box", 2), side("yellow_block", "red_box", "left", "viewer", 2)}
    assert explicit(model, "bring the cup next to the red box") == {hold("red_cup", 1), near("red_cup", "red_box", 2)}


def test_held_object_stays_held_between_pick_and_put(model):
    assert explicit(model, "pick up the cup, then go to the chair") == {
        hold("red_cup", 1), hold("red_cup", 2, "path"),
        Constraint("proximity", "base", "yellow_chair", "terminal", "active", None, 2)}


def test_and_between_manipulation_verbs_is_stages_and_motion_and_grab_is_one_stage(model):
    assert explicit(model, "grab the cup and put it on the counter") == {hold("red_cup", 1),
                                                                        on("red_cup", "white_counter", 2)}
    # a motion verb joined by "and" to a pick-up: one stage holding both (section 5's rule)
    assert explicit(model, "go to the table and grab the cup") == {Constraint("proximity", "base", "wood_table"),
                                                                   hold("red_cup")}
    # "and" between motion verbs keeps section 5's meaning inside a manipulation instruction
    assert explicit(model, "pick up the cup and go to the chair and face the table") == {
        hold("red_cup", 1), hold("red_cup", 2, "path"),
        Constraint("proximity", "base", "yellow_chair", "terminal", "active", None, 2),
        Constraint("orientation", "base", "wood_table", "terminal", "active", None, 2)}


def test_pronouns_across_the_pick_and_the_put(model):
    # "it" after a pick-up: the held object
    assert explicit(model, "pick up the red cup and put it on the table") == {hold("red_cup", 1),
                                                                             on("red_cup", "wood_table", 2)}
    # successive sentences
    assert explicit(model, "grab the blue block. now put it on the red box") == {hold("blue_block", 1),
                                                                                on("blue_block", "red_box", 2)}
    # after a put: the object that stage moved, not a noun phrase of its own clause
    assert explicit(model, "put the blue block on the table, then put the red cup to the right of it") == {
        hold("blue_block", 1), on("blue_block", "wood_table", 2), hold("red_cup", 3),
        near("red_cup", "blue_block", 4), side("red_cup", "blue_block", "right", "viewer", 4)}
    # after a motion: the object it named
    assert explicit(model, "go to the red cup and pick it up") == {Constraint("proximity", "base", "red_cup"),
                                                                   hold("red_cup")}


def test_block_and_cube_name_blocks_only_where_there_are_blocks(model):
    assert explicit(model, "go to the blue block") == {Constraint("proximity", "base", "blue_block")}
    assert explicit(model, "go to the green cube", "m_pantry") == {Constraint("proximity", "base", "green_block")}
    # no block-type object: section 3's boxes, as before
    assert explicit(model, "go to the blue block", "default") == {Constraint("proximity", "base", "blue_crate")}
    e = refusal(model, "pick up the green cube", "default")
    assert e.kind == "not-graspable" and "green_box is 0.40 m wide" in str(e)


def test_not_graspable_names_width_opening_and_what_can_be_picked_up(model):
    e = refusal(model, "pick up the red box")
    assert e.kind == "not-graspable"
    assert "red_box is 0.40 m wide; the gripper opens 0.14 m" in str(e)
    assert "objects that can be picked up here: red_cup, blue_block, green_can, yellow_block" in str(e)
    e = refusal(model, "pick up the pipe", "m_pantry")
    assert e.kind == "not-graspable" and "weighs 3.00 kg" in str(e) and "1.50 kg" in str(e)


def test_too_high_occupied_and_not_a_surface(model):
    e = refusal(model, "pick up the red cup", "m_pantry")
    assert e.kind == "too-high" and "1.20 m high" in str(e)
    e = refusal(model, "pick up the green block", "m_pantry")
    assert e.kind == "occupied" and "blue_block rests on green_block" in str(e)
    e = refusal(model, "put the red cup on the chair")
    assert e.kind == "not-a-surface" and "yellow_chair is a chair, not a surface" in str(e)
    e = refusal(model, "put the blue block on the white table", "m_pantry")
    assert e.kind == "too-high" and "tall_table" in str(e)


def test_containers(model):
    for prep in ("in", "into", "inside"):
        e = refusal(model, f"put the red cup {prep} the box")
        assert e.kind == "container" and "containers are not modelled" in str(e) and "on the counter" in str(e)


def test_two_objects(model):
    for text in ("pick up the cup and the can", "stack the blocks", "put all the cups on the shelf"):
        assert refusal(model, text).kind == "two-objects", text
    e = refusal(model, "pick up the red cup, then pick up the can")
    assert e.kind == "two-objects" and "already holds red_cup" in str(e)


def test_no_person(model):
    for text in ("bring me the red cup", "get me the can", "hand me the cup"):
        e = refusal(model, text)
        assert e.kind == "no-person" and "where the person is" in str(e) and "say where to bring it" in str(e)


def test_gripper_alone_and_verbs_with_no_meaning(model):
    for text in ("open your hand", "close the gripper"):
        e = refusal(model, text)
        assert e.kind == "cannot-do" and "not modelled" in str(e)
    for text, verb in (("swap the cups", "swap"), ("tidy up", "tidy up"), ("clear the table", "clear")):
        e = refusal(model, text)
        assert e.kind == "cannot-do" and f"'{verb}' has no meaning" in str(e)


def test_take_off_must_name_the_support(model):
    e = refusal(model, "take the blue block off the counter")
    assert "blue_block does not rest on white_counter (it rests on wood_table)" in str(e)


def test_robot_parts_keep_their_meaning(model):
    assert explicit(model, "put your gripper near the red box") == {Constraint("proximity", "gripper", "red_box")}


def test_implicit_constraints_exempt_only_the_moved_object(model):
    g = understand(model, "put the blue block on the shelf", world("m_kitchen"))
    avoided = {c.child for c in g.constraint_set if c.is_implicit_collision}
    assert "blue_block" not in avoided and "black_shelf" in avoided


def test_put_it_back_is_where_it_rested(model):
    assert explicit(model, "pick up the can, go to the table and put it back") == {
        hold("green_can", 1), hold("green_can", 2, "path"),
        Constraint("proximity", "base", "wood_table", "terminal", "active", None, 2), on("green_can", "white_counter", 3)}


def test_a_pronoun_with_nothing_before_it_is_refused(model):
    for text in ("pick it up", "put the can next to it"):
        assert refusal(model, text).kind == "no-referent", text


@pytest.mark.parametrize("text", [
    "pick up the red cup or the green can",                      # a choice of objects (second hunt, issue 23)
    "put the red cup on the shelf or the counter",               # a choice of surfaces
    "pick up the red cup or the green can, then put it on the shelf",
    "pick up a brick",                                           # two blocks fit "a brick"
])
def test_a_choice_of_objects_to_move_is_asked_never_one_picked_silently(model, text):
    # SPEC 9.7 (issue 22): the gripper takes one object, so the robot asks which; each option moves one
    q = understand(model, text, world("m_kitchen")).question
    assert q is not None and len(q.options) == 2
    moved = [{c.child for c in o.constraints if c.relation in ("holding", "on")} for o in q.options]
    placed = [{c.child for c in o.constraints if c.relation == "on"} for o in q.options]
    assert len({frozenset(m) for m in moved}) == 2 or len({frozenset(p) for p in placed}) == 2
