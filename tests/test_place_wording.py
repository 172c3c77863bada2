"""Distances, sides, the start and "between" as people word them (issue 21; SPEC 8.1, 9.1-9.3),
read by drake_dcg.language.place_wording on the repository's scenes.

Each form is checked against the set its plain SPEC wording grounds to, and against the set
written out where the reading is the point (a distance, a frame, the start). The forms were shown
by the session-3 development probes (tests/data/cases/blind/s3_*.jsonl).
"""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

from helpers import explicit_of, world

DEFAULT, KITCHEN, LIVING, YARD = (f"sdf/scenes/{n}.yaml" for n in ("default", "kitchen", "living", "yard"))


_WORLDS: dict[str, WorldModel] = {}


def cached_world(path: str) -> WorldModel:
    """The world of a scene file, loaded once for the module."""
    if path not in _WORLDS:
        _WORLDS[path] = world(path)
    return _WORLDS[path]


def grounded(model, text: str, scene: str):
    g = understand(model, text, cached_world(scene))
    assert g.question is None, f"{text!r} asked a question"
    return explicit_of(g), g


def band(child: str, d: float) -> set[Constraint]:
    """SPEC 8.1's "D from X" after a go verb: within D + 0.25 and, for D > 0.3, at least D - 0.25."""
    out = {Constraint("proximity", "base", child, "terminal", "active", round(d + 0.25, 3))}
    if d > 0.3:
        out.add(Constraint("proximity", "base", child, "terminal", "inverted", round(d - 0.25, 3)))
    return out


# --------------------------------------------------------------------------- distances

@pytest.mark.parametrize("text, metres", [
    ("go half metre from the red box", 0.5),
    ("go a half metre from the red box", 0.5),
    ("go a metre and a half from the red box", 1.5),
    ("go one and a half metres from the red box", 1.5),
    ("go 1 and a half m from the red box", 1.5),
])
def test_halves_are_read_as_numbers(model, text, metres):
    got, g = grounded(model, text, DEFAULT)
    assert got == band("red_box", metres)
    assert any(c["read"].split()[0] == f"{metres:g}" for c in g.extra["corrections"])  # reported


@pytest.mark.parametrize("text, metres", [
    ("go 1 meter distance from the red box", 1.0),
    ("stop at a distance of 1 m from the red box", 1.0),
    ("go approx 1m from the red box", 1.0),
    ("go like 50cm from the red box", 0.5),
    ("go a couple of metres from the red box", 2.0),   # "a couple of": 2 (lexicon number_words)
    ("go 3 ft from the red box", 0.914),
    ("go 20 inches from the red box", 0.508),
    ("go 0,8 m from the red box", 0.8),
])
def test_distance_wordings_give_the_about_band(model, text, metres):
    got, _ = grounded(model, text, DEFAULT)
    assert got == band("red_box", metres)


def test_half_metre_distance_reaches_the_minimum_rule(model):
    text = "Stay away from the blue crate, minimum half metre distance, and go and touch the red box."
    got, _ = grounded(model, text, DEFAULT)
    plain, _ = grounded(model, "stay at least 0.5 m away from the blue crate and touch the red box", DEFAULT)
    assert got == plain
    assert Constraint("proximity", "base", "blue_crate", "path", "inverted", 0.5) in got


def test_atleast_is_at_least(model):
    got, _ = grounded(model, "Please keep atleast half metre away from both cones and go to the hammer.", YARD)
    assert {Constraint("proximity", "base", "orange_cone", "path", "inverted", 0.5),
            Constraint("proximity", "base", "orange_cone_2", "path", "inverted", 0.5),
            Constraint("proximity", "base", "yellow_hammer", "terminal", "active")} <= got


@pytest.mark.parametrize("text", ["go to the yellow chair but stay away from it like 50cm",
                                  "go to the yellow chair and stay 50 cm away from it",
                                  "go to the yellow chair, stay about 50cm off it"])
def test_a_stay_distance_from_the_goal_itself_is_where_to_stop(model, text):
    got, _ = grounded(model, text, DEFAULT)
    assert got == band("yellow_chair", 0.5)


def test_keep_a_distance_alone_after_the_goal_is_where_to_stop(model):
    got, _ = grounded(model, "go to the yellow chair, keep 50 centimeter", DEFAULT)
    assert got == band("yellow_chair", 0.5)


@pytest.mark.parametrize("text", ["go to the yellow chair but keep away red box 50 centimeter",
                                  "go to the yellow chair but red box keep away 50 centimeter"])
def test_keep_away_in_mandarin_order(model, text):
    got, _ = grounded(model, text, DEFAULT)
    plain, _ = grounded(model, "go to the yellow chair but keep 50 cm away from the red box", DEFAULT)
    assert got == plain
    assert Constraint("proximity", "base", "red_box", "path", "inverted", 0.5) in got


@pytest.mark.parametrize("text, plain", [
    ("Back off about 3 m from the green ball.", "go about 3 m away from the green ball"),
    ("back away from the green ball a bit", "move away from the green ball"),
])
def test_backing_off(model, text, plain):
    got, _ = grounded(model, text, YARD)
    want, _ = grounded(model, plain, YARD)
    assert got == want


@pytest.mark.parametrize("text, path_child", [
    ("go to the yellow chair but stay at least 50 cm from it", "yellow_chair"),   # "at least" typed: 9.6
    ("go to the yellow chair but keep 50 cm from it", "yellow_chair"),            # "keep": along the way
    ("go to the yellow chair but stay 50 cm from the red box", "red_box"),        # another landmark
])
def test_a_stay_distance_stays_a_path_requirement_otherwise(model, text, path_child):
    got, _ = grounded(model, text, DEFAULT)
    assert Constraint("proximity", "base", path_child, "path", "inverted", 0.5) in got
    assert Constraint("proximity", "base", "yellow_chair", "terminal", "active") in got


@pytest.mark.parametrize("text", ["Go on the left of the red box, at 0,5 m.",
                                  "go at the left of the red box, stay at 0.5 m of it"])
def test_a_closing_at_distance_is_the_side_place_distance(model, text):
    got, _ = grounded(model, text, DEFAULT)
    plain, _ = grounded(model, "go 0.5 m to the left of the red box", DEFAULT)
    assert got == plain
    assert band("red_box", 0.5) <= got


def test_go_left_of_with_a_distance_ends_there(model):
    """"go left of X" alone is refused (end there or pass?); a stated distance says where to end."""
    got, _ = grounded(model, "go L of small box approx 1m", LIVING)
    plain, _ = grounded(model, "go about 1 m to the left of the small box", LIVING)
    assert got == plain and band("small_box", 1.0) <= got
    with pytest.raises(ValueError):
        understand(model, "go left of the small box", cached_world(LIVING))


def test_go_to_a_distance_in_front_of(model):
    got, _ = grounded(model, "go to 2 meter in front of purple crate", YARD)
    plain, _ = grounded(model, "go 2 m in front of the purple crate", YARD)
    assert got == plain and band("purple_crate", 2.0) <= got


# --------------------------------------------------------------------------- sides

@pytest.mark.parametrize("text", ["pls go L side of red box", "go left side of the red box",
                                  "go to left side of red box", "go to the red box left side",
                                  "stand left side of the red box"])
def test_left_side_wordings(model, text):
    got, _ = grounded(model, text, DEFAULT)
    assert got == {Constraint("proximity", "base", "red_box", "terminal", "active"),
                   Constraint("side", "base", "red_box", "terminal", "active", side="left", frame="viewer")}


@pytest.mark.parametrize("text", ["go R side of orange table", "go to orange table R side"])
def test_right_side_abbreviated(model, text):
    got, _ = grounded(model, text, KITCHEN)
    plain, _ = grounded(model, "go to the right side of the orange table", KITCHEN)
    assert got == plain
    assert Constraint("side", "base", "orange_table", "terminal", "active", side="right", frame="viewer") in got


@pytest.mark.parametrize("text", ["go far side of the blue crate", "go other side of the blue crate",
                                  "go to the blue crate other side"])
def test_far_and_other_side_are_the_far_side_from_the_robot(model, text):
    got, _ = grounded(model, text, DEFAULT)
    assert Constraint("side", "base", "blue_crate", "terminal", "active", side="back", frame="viewer") in got


@pytest.mark.parametrize("text, side", [("please go to yellow chair behind side", "back"),
                                        ("go to yellow chair back side", "back"),
                                        ("go to yellow chair front", "front")])
def test_a_side_after_a_fronted_object_is_its_own(model, text, side):
    got, _ = grounded(model, text, DEFAULT)
    assert Constraint("side", "base", "yellow_chair", "terminal", "active", side=side, frame="object") in got


@pytest.mark.parametrize("text", ["get behind the blue crate, like the side thats away from me",
                                  "go around the back of the blue crate like the far side from me"])
def test_a_restated_far_side_is_the_viewers_back(model, text):
    got, _ = grounded(model, text, DEFAULT)
    assert got == {Constraint("proximity", "base", "blue_crate", "terminal", "active"),
                   Constraint("side", "base", "blue_crate", "terminal", "active", side="back", frame="viewer")}


def test_sink_front(model):
    got, _ = grounded(model, "go to sink front", KITCHEN)
    plain, _ = grounded(model, "go to the front of the sink", KITCHEN)
    assert got == plain


def test_left_side_before_a_noun_is_the_one_on_that_side(model):
    got, _ = grounded(model, "go to right side white chair", LIVING)
    plain, _ = grounded(model, "go to the white chair on the right", LIVING)
    assert got == plain


def test_at_the_left_side_of(model):
    got, _ = grounded(model, "stop at the left side of the red box", DEFAULT)
    plain, _ = grounded(model, "stop on the left side of the red box", DEFAULT)
    assert got == plain


@pytest.mark.parametrize("text", ["go to the red box left", "go to the yellow chair back"])
def test_a_lone_side_word_after_an_object_is_not_guessed(model, text):
    """Without "side" after it, "left" / "back" may describe (learners' order) or name a part: the
    words are left as typed and refused, never read as a side."""
    with pytest.raises(ValueError):
        understand(model, text, cached_world(DEFAULT))


@pytest.mark.parametrize("text, plain", [
    ("go side of the red box", "go beside the red box"),
    ("go side of the blue crate, the far side", "go to the far side of the blue crate"),
])
def test_indian_side_of(model, text, plain):
    got, _ = grounded(model, text, DEFAULT)
    want, _ = grounded(model, plain, DEFAULT)
    assert got == want


@pytest.mark.parametrize("text, plain", [("behind blue_crate pls", "go behind the blue crate"),
                                         ("left of red_box", "go to the left of the red box"),
                                         ("between the red box and the blue crate then the chair",
                                          "go between the red box and the blue crate, then go to the chair")])
def test_a_place_without_a_verb_is_go_there(model, text, plain):
    got, _ = grounded(model, text, DEFAULT)
    want, _ = grounded(model, plain, DEFAULT)
    assert got == want


# --------------------------------------------------------------------------- the start

START = Constraint("proximity", "base", "start", "terminal", "active")


@pytest.mark.parametrize("text", ["go to the red box then back to start pos",
                                  "go to the red box, then go back to the starting place",
                                  "go to the red box, then come back at the start",
                                  "go to the red box, then come back where you started",
                                  "go to the red box, then go back to where you are standing now",
                                  "go to the red box and then revert back to the starting position"])
def test_start_wordings(model, text):
    got, _ = grounded(model, text, DEFAULT)
    assert got == {Constraint("proximity", "base", "red_box", "terminal", "active", stage=1),
                   Constraint("proximity", "base", "start", "terminal", "active", stage=2)}


# --------------------------------------------------------------------------- between

def between(a: str, b: str, window: str = "terminal") -> Constraint:
    return Constraint("between", "base", *sorted((a, b))[:1], window, "active", child2=sorted((a, b))[1])


@pytest.mark.parametrize("text", ["go to between red box and blue crate", "go to the between of red box and blue crate",
                                  "go in between the red box and the blue crate"])
def test_between_wordings(model, text):
    got, _ = grounded(model, text, DEFAULT)
    plain, _ = grounded(model, "go between the red box and the blue crate", DEFAULT)
    assert got == plain
    assert any(c.relation == "between" and {c.child, c.child2} == {"red_box", "blue_crate"} and c.window == "terminal"
               for c in got)


@pytest.mark.parametrize("text", ["go to between two orange cone", "go between the 2 cones"])
def test_a_count_names_the_pair(model, text):
    got, _ = grounded(model, text, YARD)
    assert any(c.relation == "between" and {c.child, c.child2} == {"orange_cone", "orange_cone_2"}
               and c.window == "terminal" for c in got)


def test_go_pass_between_passes(model):
    got, _ = grounded(model, "please go pass between the two cone, then go to yellow hammer", YARD)
    assert any(c.relation == "between" and c.window == "once" and c.stage == 1 for c in got)
    assert Constraint("proximity", "base", "yellow_hammer", "terminal", "active", stage=2) in got


def test_a_digit_before_a_noun_is_a_count_not_to(model):
    """"the 2 cones": texting's "2" for "to" (SPEC 9.5) never after "the"."""
    _, g = grounded(model, "drive between the 2 cones", YARD)
    assert ("2", "to") not in {(c["typed"], c["read"]) for c in g.extra["corrections"]}
