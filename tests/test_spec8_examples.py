"""Every example phrase of SPEC 8.1 - 8.4, verbatim, grounded as SPEC says (issue 11, "Done when").

Each row names the phrase SPEC gives (its objects substituted by a shipped scene's where
SPEC's are in no scene, or in one of the tiny scenes below), and the explicit constraints
SPEC gives it (implicit collision constraints aside: SPEC 5 adds them to every set, and
`test_touch_drops_the_implicit_contact` checks the one case where one goes). A row may
expect a list of alternative sets (8.3) or a refusal (exit 2: an InstructionError or
GroundingError, both ValueErrors).

The grounding comes from a trained model: `DRAKE_DCG_TEST_MODEL` names one (default: the
shipped model), so these rows check the model a branch trains, not only the shipped one.
"""
from __future__ import annotations

import pytest

from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.inference.errors import GroundingError, NoGoalError
from drake_dcg.language.errors import DistanceError, OutOfScopeError, UnknownWordError
from drake_dcg.resources import scene_path
from drake_dcg.scene.schema import load_scene, parse_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

# --------------------------------------------------------------------------- scenes

# Objects SPEC names that no shipped scene has: a drum among barrels, a green cone, a sink,
# a bottle in front of the robot. Robot at the origin facing +x.
PROPS = {"robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "workspace": [-6, 6, -6, 6], "objects": [
    {"name": "yellow_chair", "type": "chair", "color": "yellow", "size": [0.5, 0.5, 0.9], "pose": [-2.0, 2.0, 0.0]},
    {"name": "orange_table", "type": "table", "color": "orange", "size": [0.7, 1.2, 0.75], "pose": [2.0, 2.5, 0.0]},
    {"name": "white_sink", "type": "sink", "color": "white", "size": [0.5, 0.6, 0.9], "pose": [-2.0, -3.0, 0.0]},
    {"name": "red_box", "type": "box", "color": "red", "size": [0.4, 0.4, 0.4], "pose": [-1.3, 2.2, 0.0]},
    {"name": "blue_box", "type": "box", "color": "blue", "size": [0.4, 0.4, 0.4], "pose": [1.5, 1.3, 0.0]},
    {"name": "green_box", "type": "box", "color": "green", "size": [0.4, 0.4, 0.4], "pose": [4.5, -3.5, 0.0]},
    {"name": "green_bottle", "type": "bottle", "color": "green", "size": [0.1, 0.1, 0.3], "pose": [1.5, 0.2, 0.0]},
    {"name": "green_cone", "type": "cone", "color": "green", "size": [0.3, 0.3, 0.5], "pose": [-3.5, -1.0, 0.0]},
    {"name": "orange_cone", "type": "cone", "color": "orange", "size": [0.3, 0.3, 0.5], "pose": [-3.5, 0.5, 0.0]},
    {"name": "red_drum", "type": "barrel", "color": "red", "size": [0.5, 0.5, 0.8], "pose": [4.0, 4.0, 0.0]},
    {"name": "blue_barrel", "type": "barrel", "color": "blue", "size": [0.8, 0.8, 1.0], "pose": [4.5, 1.0, 0.0]},
]}
# Two chairs of different colours and heights, one of them by the only table.
CHAIRS = {"robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "workspace": [-6, 6, -6, 6], "objects": [
    {"name": "white_chair", "type": "chair", "color": "white", "size": [0.5, 0.5, 0.9], "pose": [2.0, 2.0, 0.0]},
    {"name": "black_chair", "type": "chair", "color": "black", "size": [0.5, 0.5, 1.1], "pose": [-2.0, 2.0, 0.0]},
    {"name": "orange_table", "type": "table", "color": "orange", "size": [0.6, 1.0, 0.75], "pose": [-2.0, 0.8, 0.0]},
]}
INLINE = {"props": PROPS, "chairs": CHAIRS}


_WORLDS: dict[str, WorldModel] = {}


def world(name: str) -> WorldModel:
    if name not in _WORLDS:
        scene = parse_scene(INLINE[name], name) if name in INLINE else load_scene(scene_path(name))
        _WORLDS[name] = WorldModel.from_scene(scene)
    return _WORLDS[name]


# --------------------------------------------------------------------------- constraints


def P(child, parent="base", window="terminal", expr="active", d=None, stage=None):
    return Constraint("proximity", parent, child, window, expr, d, stage)


def HY(child, expr, window="terminal", stage=None):
    return Constraint("half_plane_y", "base", child, window, expr, None, stage)


def HX(child, expr, window="terminal", stage=None):
    return Constraint("half_plane_x", "base", child, window, expr, None, stage)


def O(child, expr="active", stage=None):
    return Constraint("orientation", "base", child, "terminal", expr, None, stage)


def T(child, parent="gripper", stage=None):
    return Constraint("contact", parent, child, "terminal", "active", None, stage)


def about(child, d, **kw):
    """SPEC 8.1: "about D from X" is active D + 0.25 and, when D > 0.3, inverted D - 0.25."""
    out = [P(child, d=round(d + 0.25, 3), **kw)]
    if d > 0.3:
        out.append(P(child, expr="inverted", d=round(d - 0.25, 3), **kw))
    return out


class Alt(tuple):
    """Expected alternatives (SPEC 8.3): a set of explicit sets."""


def explicit_sets(g) -> set[frozenset]:
    return {frozenset(c for c in s if not c.is_implicit_collision) for s in g.alternative_sets}


def as_sides(c, w, text):
    """Section 8's half-plane answer as SPEC 9.1 says it now (a side in the frame 9.1's rules give)."""
    from drake_dcg.inference.places import frame_hint, side_of

    return side_of(c, w, frame_hint(text.lower())[0])


def check(model, scene, text, want):
    w = world(scene)
    if isinstance(want, type) and issubclass(want, Exception):
        with pytest.raises(want):
            ground_instruction(model, text, w).answered()
        return
    from drake_dcg.inference.places import AmbiguousSideError

    expected = {frozenset(s) for s in want} if isinstance(want, Alt) else {frozenset(want)}
    try:
        expected = {frozenset(as_sides(c, w, text) for c in s) for s in expected}  # SPEC 9.1 relabelling
    except AmbiguousSideError:  # SPEC 9.1: both frames fit, a question naming both readings (exit 2)
        with pytest.raises(AmbiguousSideError) as e:
            ground_instruction(model, text, w).answered()
        assert len(e.value.options) == 2 and "own" in str(e.value) and "as you see it" in str(e.value)
        return
    got = explicit_sets(ground_instruction(model, text, w))
    assert got == expected, f"{text!r} in {scene}: got {got}, SPEC says {expected}"


# --------------------------------------------------------------------------- 8.1 distances

D81 = [
    # within D of X, less than / no more than / at most / no further than D from X, closer than D to X
    ("go within 2 m of the red box", [P("red_box", d=2.0)]),
    ("go less than 2 m from the red box", [P("red_box", d=2.0)]),
    ("go no more than 2 m from the red box", [P("red_box", d=2.0)]),
    ("go at most 2 m from the red box", [P("red_box", d=2.0)]),
    ("go no further than 2 m from the red box", [P("red_box", d=2.0)]),
    ("go closer than 2 m to the red box", [P("red_box", d=2.0)]),
    # at least / more than / further than / farther than D from X, D or more from X; stay / keep D away from X
    ("go at least 2 m from the red box", [P("red_box", expr="inverted", d=2.0)]),
    ("go more than 2 m from the red box", [P("red_box", expr="inverted", d=2.0)]),
    ("go further than 2 m from the red box", [P("red_box", expr="inverted", d=2.0)]),
    ("go farther than 2 m from the red box", [P("red_box", expr="inverted", d=2.0)]),
    ("go 2 m or more from the red box", [P("red_box", expr="inverted", d=2.0)]),
    ("stay 2 m away from the red box", [P("red_box", window="path", expr="inverted", d=2.0)]),
    ("keep 2 m away from the red box", [P("red_box", window="path", expr="inverted", d=2.0)]),
    # D from X, about / around / roughly / approximately D from X, go D away from X
    ("go 2 m from the red box", about("red_box", 2.0)),
    ("go about 2 m from the red box", about("red_box", 2.0)),
    ("go around 2 m from the red box", about("red_box", 2.0)),
    ("go roughly 2 m from the red box", about("red_box", 2.0)),
    ("go approximately 2 m from the red box", about("red_box", 2.0)),
    ("go 2 m away from the red box", about("red_box", 2.0)),
    ("go about 30 cm from the red box", about("red_box", 0.3)),  # D <= 0.3: the upper bound alone
    # P and W as the verb gives them: a robot part, a while-clause
    ("put your gripper within 10 cm of the red box", [P("red_box", parent="gripper", d=0.1)]),
    ("go to the green box while staying at least 2 m from the red box",
     [P("green_box"), P("red_box", window="path", expr="inverted", d=2.0)]),
    # units: m, metre(s), meter(s), cm, centimetre(s), centimeter(s), ft, foot, feet
    ("go within 1 metre of the red box", [P("red_box", d=1.0)]),
    ("go within 2 metres of the red box", [P("red_box", d=2.0)]),
    ("go within 1 meter of the red box", [P("red_box", d=1.0)]),
    ("go within 2 meters of the red box", [P("red_box", d=2.0)]),
    ("go within 150 cm of the red box", [P("red_box", d=1.5)]),
    ("go within 150 centimetres of the red box", [P("red_box", d=1.5)]),
    ("go within 150 centimeters of the red box", [P("red_box", d=1.5)]),
    ("go within 5 ft of the red box", [P("red_box", d=1.524)]),
    ("go within 1 foot of the red box", [P("red_box", d=0.305)]),
    ("go within 3 feet of the red box", [P("red_box", d=0.914)]),
    # numbers: digits and decimals (2, 1.5, 0.75), one to ten, "a" / "one" before a unit, "half a metre"
    ("go within 1.5 m of the red box", [P("red_box", d=1.5)]),
    ("go within 0.75 m of the red box", [P("red_box", d=0.75)]),
    ("go within two metres of the red box", [P("red_box", d=2.0)]),
    ("go within ten feet of the red box", [P("red_box", d=3.048)]),
    ("go within a metre of the red box", [P("red_box", d=1.0)]),
    ("go within one metre of the red box", [P("red_box", d=1.0)]),
    ("go within half a metre of the red box", [P("red_box", d=0.5)]),
    # written together: "50cm", "1.5m"
    ("go within 50cm of the red box", [P("red_box", d=0.5)]),
    ("go within 1.5m of the red box", [P("red_box", d=1.5)]),
    # a stated distance is always written, also when it equals a section 4 default
    ("go within 80 cm of the red box", [P("red_box", d=0.8)]),
    # "stay at least 2 m from X" asks for more than the 1 m of avoiding
    ("stay at least 2 m from the red box", [P("red_box", window="path", expr="inverted", d=2.0)]),
    ("go to the green box while staying away from the red box", [P("green_box"), P("red_box", "base", "path", "inverted")]),
    # a number without a unit, or outside [0.05, 20] m, exits 2 naming it
    ("go within 2 of the red box", DistanceError),
    ("go within 30 m of the red box", DistanceError),
    ("go within 2 cm of the red box", DistanceError),
]


@pytest.mark.parametrize("text, want", D81, ids=[t for t, _ in D81])
def test_spec_8_1_distances(model, text, want):
    check(model, "default", text, want)


# --------------------------------------------------------------------------- 8.2 stages

D82 = [
    ("go to the red box, then face the yellow chair", [P("red_box", stage=1), O("yellow_chair", stage=2)]),
    ("go to the red box and then to the blue crate", [P("red_box", stage=1), P("blue_crate", stage=2)]),
    ("first touch the blue crate, then go to the yellow chair", [T("blue_crate", stage=1), P("yellow_chair", stage=2)]),
    ("go to the red box, after that the blue crate, and finally the green box",
     [P("red_box", stage=1), P("blue_crate", stage=2), P("green_box", stage=3)]),
    ("after touching the green box, go to the red box", [T("green_box", stage=1), P("red_box", stage=2)]),
    ("before going to the red box, face the chair", [O("yellow_chair", stage=1), P("red_box", stage=2)]),
]


@pytest.mark.parametrize("text, want", D82, ids=[t for t, _ in D82])
def test_spec_8_2_stages(model, text, want):
    check(model, "default", text, want)


# --------------------------------------------------------------------------- 8.3 alternatives

BOXES = ("red_box", "blue_crate", "green_box")
D83 = [
    ("default", "go near the red box or the blue crate", Alt([[P("red_box")], [P("blue_crate")]])),
    ("kitchen", "go to the left or the right of the table",
     Alt([[P("orange_table"), HY("orange_table", "active")], [P("orange_table"), HY("orange_table", "inverted")]])),
    ("default", "face the chair or touch the green box", Alt([[O("yellow_chair")], [T("green_box")]])),
    ("default", "go to a box", Alt([[P(b)] for b in BOXES])),
    ("default", "go to any box", Alt([[P(b)] for b in BOXES])),
    ("kitchen", "go to a box", [P("red_box")]),  # "a box" with one box in the scene is that box
    ("default", "go to any box except the red one", Alt([[P("blue_crate")], [P("green_box")]])),
    ("default", "go to a box other than the red box", Alt([[P("blue_crate")], [P("green_box")]])),
    ("default", "go to any box but the red one", Alt([[P("blue_crate")], [P("green_box")]])),
    # every table of the scene is an alternative, also one whose name says "counter"
    ("kitchen", "go to any table", Alt([[P("orange_table")], [P("black_counter")]])),
    ("default", "go to the box", GroundingError),  # "the box" with several boxes: exit 2
    ("default", "go to any chair except the yellow one", GroundingError),  # nothing left of "chair"
]


@pytest.mark.parametrize("scene, text, want", D83, ids=[t for _, t, _ in D83])
def test_spec_8_3_alternatives(model, scene, text, want):
    check(model, scene, text, want)


# --------------------------------------------------------------------------- 8.4 broader wording

GO_RED = [P("red_box")]
D84 = [
    # courtesy, greetings and framing add nothing
    *[("default", t, GO_RED) for t in [
        "please go to the red box", "pls go to the red box", "kindly go to the red box", "just go to the red box",
        "now go to the red box", "go ahead and go to the red box", "could you go to the red box",
        "can you go to the red box", "would you go to the red box", "will you go to the red box",
        "would you mind going to the red box", "I want you to go to the red box", "I need you to go to the red box",
        "I'd like you to go to the red box", "let's go to the red box", "robot, go to the red box",
        "hey robot, go to the red box", "hi robot! go to the red box", "hello, go to the red box",
        "ok, go to the red box", "okay, go to the red box", "go to the red box, thanks",
        "go to the red box, thank you", "go to the red box :)", "go to the red box!!!", "could you go to the red box??"]],
    # stand, park, stop and wait with a place, "get to" mean go; "over to", "up to" mean to
    ("default", "stand beside the red box", GO_RED),
    ("default", "wait next to the red box", GO_RED),
    ("default", "park by the red box", GO_RED),
    ("default", "stop at the red box", GO_RED),
    ("default", "stop", OutOfScopeError),
    ("default", "get to the red box", GO_RED),
    ("default", "drive over to the red box", GO_RED),
    ("default", "go up to the red box", GO_RED),
    ("default", "reach for the red box", [P("red_box", parent="gripper")]),
    ("default", "reach the red box with your hand", [P("red_box", parent="gripper")]),
    ("default", "put your hand on the red box", [T("red_box")]),
    ("default", "put your gripper on the red box", [T("red_box")]),
    ("default", "go to the left side of the red box", [P("red_box"), HY("red_box", "active")]),
    ("default", "go to the right side of the red box", [P("red_box"), HY("red_box", "inverted")]),
    ("default", "go to the front side of the red box", [P("red_box"), HX("red_box", "active")]),
    ("default", "go to the back side of the red box", [P("red_box"), HX("red_box", "inverted")]),
    ("default", "approach the left side of the red box", [P("red_box"), HY("red_box", "active")]),
    # serial verbs are one verb phrase
    ("default", "go stand beside the red box", GO_RED),
    ("default", "go and touch the red box", [T("red_box")]),
    ("default", "reach out and touch the red box", [T("red_box")]),
    # connectives: "but" like "and", a comma between verb phrases, a trailing participle
    ("default", "go to the red box but face the yellow chair", [P("red_box"), O("yellow_chair")]),
    ("kitchen", "walk to the sink, stay away from the fridge",
     [P("white_sink"), P("white_fridge", window="path", expr="inverted")]),
    ("default", "go to the red box, avoiding the yellow chair",
     [P("red_box"), P("yellow_chair", window="path", expr="inverted")]),
    # names settle types
    ("default", "go to the crate", [P("blue_crate")]),
    ("props", "go to the drum", [P("red_drum")]),
    # plurals and counts
    ("yard", "go near the cones", [P("orange_cone"), P("orange_cone_2")]),
    ("yard", "go near the two cones", [P("orange_cone"), P("orange_cone_2")]),
    ("living", "go near both boxes", [P("small_box"), P("big_box")]),
    ("props", "go near both boxes", GroundingError),  # three boxes: the count does not match
    ("props", "avoid the barrels", [P("red_drum", window="path", expr="inverted"),
                                    P("blue_barrel", window="path", expr="inverted")]),
    ("living", "go to the couch without bumping into the chairs", [P("blue_couch")]),
    ("chairs", "touch the taller of the two chairs", [T("black_chair")]),
    # moving / still / stationary
    ("moving", "go to the moving box", [P("blue_crate")]),
    ("moving", "go to the still cone", [P("yellow_cone")]),
    ("moving", "go to the stationary cone", [P("yellow_cone")]),
    # it, that, them, one
    ("default", "go to the red box and touch it", [P("red_box"), T("red_box")]),
    ("default", "go to the red box and face that", [P("red_box"), O("red_box")]),
    ("default", "go near the red box and the green box and face them",
     [P("red_box"), P("green_box"), O("red_box"), O("green_box")]),
    ("default", "go to the red box, then the blue one", [P("red_box", stage=1), P("blue_crate", stage=2)]),
    ("default", "face the blue one", [O("blue_crate")]),
    ("default", "touch it", GroundingError),  # a pronoun with nothing before it
    ("props", "see the green cone? go touch it", [T("green_cone")]),
    ("chairs", "There is a white chair over there. Face it.", [O("white_chair")]),
    ("props", "The big barrel: go near it.", [P("blue_barrel")]),
    # relative to the robot (bearing sectors at the start)
    ("props", "touch the bottle in front of you", [T("green_bottle")]),
    ("default", "touch the box on your left", [T("red_box")]),
    ("default", "touch the box to your left", [T("red_box")]),
    ("default", "touch the box on the left", [T("red_box")]),
    ("default", "touch the box on your right", [T("green_box")]),
    ("default", "touch the box to your right", [T("green_box")]),
    ("default", "touch the box on the right", [T("green_box")]),
    ("living", "touch the box ahead of you", [T("small_box")]),
    ("moving", "touch the box behind you", [T("green_box")]),
    # superlatives relative to a landmark
    ("props", "go to the box nearest the chair", [P("red_box")]),
    ("props", "go to the box nearest to the chair", [P("red_box")]),
    ("props", "go to the box closest to the table", [P("blue_box")]),
    ("props", "go to the box farthest from the sink", [P("green_box")]),
    # disjunctive describing words
    ("chairs", "go to the white or the black chair", Alt([[P("white_chair")], [P("black_chair")]])),
    ("chairs", "go to the white or black chair", Alt([[P("white_chair")], [P("black_chair")]])),
    ("default", "go to the red box or the green box, whichever", Alt([[P("red_box")], [P("green_box")]])),
    ("default", "go to either the red box or the green box", Alt([[P("red_box")], [P("green_box")]])),
    ("default", "go to the red box or the green box, doesn't matter which", Alt([[P("red_box")], [P("green_box")]])),
    # facing, facing away
    ("default", "point at the yellow chair", [O("yellow_chair")]),
    ("default", "point yourself toward the yellow chair", [O("yellow_chair")]),
    ("default", "turn to face the yellow chair", [O("yellow_chair")]),
    ("default", "face away from the yellow chair", [O("yellow_chair", "inverted")]),
    ("default", "turn away from the yellow chair", [O("yellow_chair", "inverted")]),
    ("default", "turn your back to the yellow chair", [O("yellow_chair", "inverted")]),
    # attachment: the reading whose referring expressions each pick one object wins
    ("chairs", "go to the chair by the table", [P("black_chair")]),
    # letter case, a missing article, a dash, colon or full stop between sentences
    ("default", "Go To The Red Box", GO_RED),
    ("kitchen", "go to sink", [P("white_sink")]),
    ("default", "go to the red box - then face the yellow chair", [P("red_box", stage=1), O("yellow_chair", stage=2)]),
    ("default", "go to the red box. then face the yellow chair", [P("red_box", stage=1), O("yellow_chair", stage=2)]),
    # staying near along the way
    ("default", "go to the red box while staying near the green box", [P("red_box"), P("green_box", window="path")]),
    ("default", "go to the red box while staying close to the green box", [P("red_box"), P("green_box", window="path")]),
    ("default", "go to the red box while staying next to the green box", [P("red_box"), P("green_box", window="path")]),
    ("default", "keep near the green box while going to the red box", [P("red_box"), P("green_box", window="path")]),
    ("default", "go to the red box while staying to the left of the green box",
     [P("red_box"), P("green_box", window="path"), HY("green_box", "active", window="path")]),
    # touching with the body
    ("default", "touch the red box with your base", [T("red_box", parent="robot")]),
    ("default", "touch the red box with the robot", [T("red_box", parent="robot")]),
    ("default", "touch the red box with yourself", [T("red_box", parent="robot")]),
    # negated places
    ("default", "go to the red box but don't go near the green box",
     [P("red_box"), P("green_box", window="path", expr="inverted")]),
    ("default", "go to the red box and do not go near the green box",
     [P("red_box"), P("green_box", window="path", expr="inverted")]),
    ("default", "go to the red box and never go near the green box",
     [P("red_box"), P("green_box", window="path", expr="inverted")]),
    ("default", "go to the red box but don't get close to the green box",
     [P("red_box"), P("green_box", window="path", expr="inverted")]),
    ("default", "go to the red box but don't get near to the green box",
     [P("red_box"), P("green_box", window="path", expr="inverted")]),
    ("default", "go to the red box but don't get to the green box",
     [P("red_box"), P("green_box", window="path", expr="inverted")]),
    ("default", "go to the red box and do not approach the green box",
     [P("red_box"), P("green_box", window="path", expr="inverted")]),
    ("default", "go to the red box and don't touch the green box", GO_RED),
    ("default", "go to the red box and do not bump into the green box", GO_RED),
    ("default", "go to the red box and do not hit the green box", GO_RED),
    ("default", "don't face the red box", OutOfScopeError),  # other negations exit 2
    ("default", "don't touch the yellow chair", NoGoalError),  # no goal understood
    ("living", "don't go near the couch", [P("blue_couch", window="path", expr="inverted")]),
    # words outside the lexicon exit 2
    ("default", "go to the red box and frobnicate the chair", UnknownWordError),
]


@pytest.mark.parametrize("scene, text, want", D84, ids=[t for _, t, _ in D84])
def test_spec_8_4_broader_wording(model, scene, text, want):
    check(model, scene, text, want)


def test_touch_drops_the_implicit_contact(model):
    """SPEC 8.4: "touch X with your base": X is touched, so its implicit contact constraint goes."""
    g = ground_instruction(model, "touch the red box with your base", world("default"))
    implicit = {c.child for c, _ in g.constraints if c.is_implicit_collision}
    assert implicit == {"blue_crate", "green_box", "yellow_chair"}
