"""Phrasing families blind testers typed that were refused although SPEC (or a robotics user)
gives them a meaning (issue 11; the choices where SPEC is silent: docs/semantics.md).

Grounded by the model `DRAKE_DCG_TEST_MODEL` names (default: the shipped one), with the
scenes and helpers of test_spec8_examples.
"""
from __future__ import annotations

import pytest

from drake_dcg.inference.errors import GroundingError
from drake_dcg.language.errors import OutOfScopeError
from drake_dcg.language.parser import parse
from drake_dcg.language.structure import analyse_structure
from drake_dcg.lexicon import load_lexicon
from drake_dcg.symbols import MAX_STAGES

from test_spec8_examples import HX, HY, O, P, T, Alt, about, check  # the model fixture: tests/conftest.py

FAMILIES = [
    # 1. "around D" is "about D" (SPEC 8.1); "turn around", "go around X" stay out of scope
    ("default", "go around 2 m from the red box", about("red_box", 2.0)),
    ("default", "go around two metres from the red box", about("red_box", 2.0)),
    ("default", "turn around", OutOfScopeError),
    ("default", "go around the red box", OutOfScopeError),
    # 2. a distance after the other go verbs of SPEC 8.4 (get to, stand, park, wait, stop, head, over to)
    ("living", "get to about 1.5 m from the couch", about("blue_couch", 1.5)),
    ("kitchen", "stand within 1 m of the chair", [P("red_chair", d=1.0)]),
    ("yard", "park 2 m from the barrel", about("blue_barrel", 2.0)),
    ("kitchen", "wait 1 m from the sink", about("white_sink", 1.0)),
    ("kitchen", "stop about 1 m from the sink", about("white_sink", 1.0)),
    ("yard", "head 2 m from the barrel", about("blue_barrel", 2.0)),
    ("default", "drive over to within 2 m of the red box", [P("red_box", d=2.0)]),
    ("default", "get to within 1.5 m of the red box", [P("red_box", d=1.5)]),
    # 3. a distance with a side: the side's half-plane and the 8.1 band of the qualifier
    ("default", "go 1m to the right of the green box", [*about("green_box", 1.0), HY("green_box", "inverted")]),
    ("kitchen", "stop 2 m in front of the fridge", [*about("white_fridge", 2.0), HX("white_fridge", "active")]),
    ("kitchen", "stand half a metre behind the chair", [*about("red_chair", 0.5), HX("red_chair", "inverted")]),
    ("default", "go within 1 m to the left of the red box", [P("red_box", d=1.0), HY("red_box", "active")]),
    # ... and as two places of the verb: the pronoun's reading inside "the box 1 m from it" fails,
    # so the verb's two places win (SPEC 8.4 attachment; it grounded to the plain proximity: blind probe 5)
    ("kitchen", "stand in front of the fridge, about 1 m from it", [*about("white_fridge", 1.0),
                                                                     HX("white_fridge", "active")]),
    ("default", "go to the left of the red box, within 1 m of it", [P("red_box", d=1.0), HY("red_box", "active")]),
    # 4. "on the left / right side of X" is the side of X
    ("living", "get on the left side of the couch", [P("blue_couch"), HY("blue_couch", "active")]),
    ("living", "go on the right side of the couch", [P("blue_couch"), HY("blue_couch", "inverted")]),
    # 5. "over by" is "by", like "over to"
    ("kitchen", "move your gripper over by the sink", [P("white_sink", parent="gripper")]),
    ("kitchen", "go over by the fridge", [P("white_fridge")]),
    # 6. a robot-relative place before the noun: "the left X" is "the X on the left" (SPEC 8.4 sectors)
    ("living", "touch the left white chair", [T("white_chair")]),
    ("living", "touch the right chair", [T("white_chair_2")]),
    ("yard", "go to the right cone", [P("orange_cone_2")]),
    ("kitchen", "go to the left chair", GroundingError),  # the only chair is on the robot's right
    # 7. an indefinite is every object of its type (SPEC 8.3), also one whose name says otherwise
    ("kitchen", "touch any table except the orange one", [T("black_counter")]),
    ("kitchen", "go to any table", Alt([[P("orange_table")], [P("black_counter")]])),
    # a stage without a verb joined to a verb phrase: the verb carries into the first conjunct,
    # the second belongs to that stage (a comma joins like "and"; blind probe 4)
    ("default", "touch the red box, then the blue crate, keep clear of the chair",
     [T("red_box", stage=1), T("blue_crate", stage=2), P("yellow_chair", window="path", expr="inverted", stage=2)]),
    ("default", "go to the red box, then the blue crate and face the chair",
     [P("red_box", stage=1), P("blue_crate", stage=2), O("yellow_chair", stage=2)]),
    # "either" before the verb of a choice of objects or places (blind probe 4)
    ("default", "either touch the green box or the red box", Alt([[T("green_box")], [T("red_box")]])),
    ("default", "either go to the red box or the green box", Alt([[P("red_box")], [P("green_box")]])),
    # a pronoun whose antecedent is in another disjunct keeps it (SPEC 8.4: the object named last before it)
    ("default", "go to the left of the chair or to the right of it",
     Alt([[P("yellow_chair"), HY("yellow_chair", "active")], [P("yellow_chair"), HY("yellow_chair", "inverted")]])),
    ("default", "go to the red box or the blue crate and touch it",
     Alt([[P("red_box"), T("red_box")], [P("blue_crate"), T("blue_crate")]])),
    # "the one" with a place and no describing word takes the noun before it (blind probe 6)
    ("living", "touch any chair except the one on your left", [T("white_chair_2")]),
    ("default", "go to the blue crate, then the one on your right", [P("blue_crate", stage=1), P("green_box", stage=2)]),
    # 8. a negated touch after the stages adds nothing; a negated place there holds in every stage
    ("living", "go to the couch, then the table, and don't hit either white chair",
     [P("blue_couch", stage=1), P("black_table", stage=2)]),
    ("living", "go to the couch, then the table, and don't bump into the chairs",
     [P("blue_couch", stage=1), P("black_table", stage=2)]),
    ("living", "go to the couch, then the table, but don't go near the red ball",
     [P("blue_couch", stage=1), P("red_ball", window="path", expr="inverted", stage=1),
      P("black_table", stage=2), P("red_ball", window="path", expr="inverted", stage=2)]),
    ("yard", "go to the barrel and don't go near any cone",  # under a negation "any" is every one
     [P("blue_barrel"), P("orange_cone", window="path", expr="inverted"),
      P("orange_cone_2", window="path", expr="inverted")]),
    ("living", "touch either white chair", Alt([[T("white_chair")], [T("white_chair_2")]])),
]


@pytest.mark.parametrize("scene, text, want", FAMILIES, ids=[t for _, t, _ in FAMILIES])
def test_phrasing_families(model, scene, text, want):  # noqa: F811
    check(model, scene, text, want)


def structure(text: str) -> list[str]:
    return analyse_structure(parse(text, k=1)[0], load_lexicon(), MAX_STAGES).describe()


def test_a_position_word_before_the_noun_is_the_bearing_phrase_after_it():
    assert structure("touch the left white chair") == ["goal: touch the white chair on the left"]


def test_a_negation_after_the_stages_joins_every_stage():
    assert structure("go to the couch, then the table, and don't go near the ball") == [
        "stage 1: go to the couch and do n't go near the ball",
        "stage 2: go to the table and do n't go near the ball"]


def test_either_without_or_is_any_and_plural_under_a_negation():
    assert structure("touch either white chair") == ["goal: touch any white chair"]
    assert structure("go to the couch and don't hit either white chair") == [
        "goal: go to the couch and do n't hit the white chairs"]
