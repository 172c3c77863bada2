"""SPEC 9.1-9.3 wording through `ground_instruction` with the shipped model: sides in their
frames, explicit frame words, the ambiguous left/right, the start, between, past, via; and the
round-3 cases of these families (shared/cases/round3.jsonl, copied under tests/data/cases)."""
from __future__ import annotations

from pathlib import Path

import pytest

from drake_dcg.cases import load_cases
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.inference.evaluate import evaluate
from drake_dcg.inference.places import AmbiguousSideError, PairCountError
from drake_dcg.resources import scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import START, Constraint
from drake_dcg.world import WorldModel

CASES = Path(__file__).parent / "data" / "cases" / "round3_places.jsonl"


def world(name):
    return WorldModel.from_scene(load_scene(scene_path(name)))


def explicit(model, text, scene="default"):
    g = ground_instruction(model, text, world(scene))
    return {c for c in g.constraint_set if not c.is_implicit_collision}


def side(child, which, frame, window="terminal", stage=None):
    return Constraint("side", "base", child, window, "active", None, stage, side=which, frame=frame)


def near(child, window="terminal", d=None, stage=None):
    return Constraint("proximity", "base", child, window, "active", d, stage)


def test_round3_cases_of_sides_start_and_between_are_all_right(model):
    report = evaluate(model, load_cases(CASES))
    assert report["n"] == 12
    wrong = [(c["id"], c["error"]) for c in report["cases"] if not c["correct"]]
    assert not wrong


@pytest.mark.parametrize("text, want", [
    # Not fronted: as the robot sees it (the crate's far side is behind it).
    ("go behind the blue crate", {near("blue_crate"), side("blue_crate", "back", "viewer")}),
    ("go to the right of the red box", {near("red_box"), side("red_box", "right", "viewer")}),
    # Fronted: front / back are the chair's own.
    ("stand in front of the yellow chair", {near("yellow_chair"), side("yellow_chair", "front", "object")}),
    # Explicit wording settles the frame, for any type.
    ("go to the red box's left side", {near("red_box"), side("red_box", "left", "object")}),
    ("go to the left of the red box, as you see it", {near("red_box"), side("red_box", "left", "viewer")}),
    ("go to the left of the yellow chair as you see it", {near("yellow_chair"), side("yellow_chair", "left", "viewer")}),
    ("go to the yellow chair's own left", {near("yellow_chair"), side("yellow_chair", "left", "object")}),
])
def test_sides_take_the_frame_spec_9_1_gives(model, text, want):
    assert explicit(model, text) == want


def test_the_left_of_a_fronted_object_seen_from_its_front_names_both_readings(model):
    # The default scene's chair at (-1.6, 1.3) faces +x: the robot at the origin is not behind it.
    with pytest.raises(AmbiguousSideError) as e:
        ground_instruction(model, "go to the left of the yellow chair", world("default")).answered()
    msg = str(e.value)
    assert "yellow_chair's own left" in msg and "your left as you look at it" in msg
    frames = [{c.frame for c in o if c.relation == "side"} for o in e.value.options]
    assert frames == [{"object"}, {"viewer"}]


def test_from_behind_a_fronted_object_its_left_is_its_own(model):
    # The robot starts behind the chair (the chair faces +x, the robot is at -x of it).
    from dataclasses import replace

    w = world("default")
    w = replace(w, robot_pose=(-3.0, 1.3, 0.0))
    g = ground_instruction(model, "go to the left of the yellow chair", w)
    assert side("yellow_chair", "left", "object") in g.constraint_set


@pytest.mark.parametrize("text, want", [
    ("go to the red box, then come back", {near("red_box", stage=1), near(START, stage=2)}),
    ("go to the red box, then go back to where you started", {near("red_box", stage=1), near(START, stage=2)}),
    ("return to the start", {near(START)}),
    ("stay here and face the red box", {near(START, "path", 0.3),
                                        Constraint("orientation", "base", "red_box")}),
    ("pass the green box, then go to the red box", {near("green_box", "once", 1.0, stage=1),
                                                    near("red_box", stage=2)}),
    ("go past the green box on the right to the red box", {side("green_box", "right", "viewer", "once"),
                                                           near("red_box")}),
    ("go to the red box via the green box", {near("red_box"), near("green_box", "once")}),
    ("go by the green box", {near("green_box")}),  # section 5's "next to", not a pass
])
def test_start_past_and_via(model, text, want):
    assert explicit(model, text) == want


@pytest.mark.parametrize("text, window", [
    ("stop between the red box and the blue crate", "terminal"),
    ("go through the gap between the red box and the blue crate", "once"),
    ("drive between the blue crate and the red box", "once"),
])
def test_between_in_either_order(model, text, window):
    assert explicit(model, text) == {Constraint("between", "base", "red_box", window, child2="blue_crate")}


def test_between_a_plural_names_exactly_two(model):
    assert explicit(model, "stop between the two cones", "yard") == {
        Constraint("between", "base", "orange_cone", child2="orange_cone_2")}
    with pytest.raises(PairCountError, match="names 1 object"):
        ground_instruction(model, "stop between the chairs", world("default")).answered()


def test_instructions_without_these_families_are_the_dcgs_answer(model):
    """Nothing of section 5 / 8 changes but the sides: a plain goal keeps its set."""
    assert explicit(model, "go to the red box and face the green box") == {
        near("red_box"), Constraint("orientation", "base", "green_box")}


@pytest.mark.parametrize("text", ["don't go behind the blue crate",
                                  "go to the red box without going behind the blue crate",
                                  "never go to the left of the red box"])
def test_a_side_inside_a_negation_is_refused_not_read_as_the_side(model, text):
    from drake_dcg.inference.errors import GroundingError

    with pytest.raises(GroundingError, match="keep off a side"):
        ground_instruction(model, text, world("default")).answered()


def test_from_here_is_the_viewer_frame_but_dont_move_from_here_is_the_start(model):
    assert side("yellow_chair", "left", "viewer") in explicit(model, "go to the left of the yellow chair from here")
    assert explicit(model, "don't move from here and face the red box") == {
        near(START, "path", 0.3), Constraint("orientation", "base", "red_box")}
