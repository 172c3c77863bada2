"""Issue 21: the forms German-, Spanish- and French-speaking learners of English type
(drake_dcg.language.learner_forms), one family per test, each through the front end with the
shipped model: the grounded set is what the plain English wording gives, every change is
reported, and the near misses of each family are still refused (never an exit 0 that means
something else). The sentences are new ones of each construction, not the probes' own."""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.language.errors import DistanceError, UnknownWordError
from drake_dcg.language.learner_forms import compound_readings, learner_tables
from drake_dcg.lexicon import load_lexicon
from drake_dcg.symbols import START, Constraint

from helpers import avoid, explicit, face, go, reported, same_as, touch, world


def side(x, face, frame, stage=None):
    return Constraint("side", "base", x, "terminal", "active", None, stage, side=face, frame=frame)


# 1. a side "from" X for "of" X; "nearby of"; "on the left side" as a describing place
def test_side_from_is_side_of(model):
    assert explicit(model, "go on the right side from the green box") == {go("green_box"),
                                                                         side("green_box", "right", "viewer")}
    assert explicit(model, "drive behind from the red box") == {go("red_box"), side("red_box", "back", "viewer")}
    assert "read 'behind from' as 'behind'" in reported(model, "drive behind from the red box")
    same_as(model, "go to the left side from the blue crate", "go to the left side of the blue crate")
    assert explicit(model, "go nearby of the yellow chair") == {go("yellow_chair")}
    same_as(model, "go to the white chair on the left side", "go to the white chair on the left", "living")


def test_side_from_near_misses_are_refused(model):
    with pytest.raises(ValueError):  # "front" with no "in" / "the" is no place
        understand(model, "go front from the red box", world("default"))
    with pytest.raises(ValueError):  # "from" after a side with no object after it stays as typed
        understand(model, "go to the left side from", world("default"))


# 2. "make a stop" is "stop" (a place: go there); "and stop (there)" ends the stage
def test_make_a_stop(model):
    assert explicit(model, "make a stop near the green box") == {go("green_box")}
    assert "read 'make a stop' as 'stop'" in reported(model, "make a stop near the green box")
    assert explicit(model, "go to the red box and make there a stop on the left side from it") == \
        {go("red_box"), side("red_box", "left", "viewer")}
    assert explicit(model, "drive behind the blue crate and stop there") == {go("blue_crate"),
                                                                            side("blue_crate", "back", "viewer")}
    assert "ignored: 'and stop there'" in reported(model, "drive behind the blue crate and stop there")


def test_a_stop_in_front_of_a_fronted_object_faces_it(model):
    # fronted types (SPEC 9.1: chair, couch, sink, fridge) are used from their front: the stop faces them
    assert explicit(model, "make a stop in front from the fridge", "kitchen") == \
        {go("white_fridge"), side("white_fridge", "front", "object"), face("white_fridge")}
    assert face("blue_couch") in explicit(model, "put yourself in front of the couch", "living")
    # any other type: the place only, as the words say
    assert explicit(model, "make a stop in front of the green box") == {go("green_box"),
                                                                       side("green_box", "front", "viewer")}


def test_make_a_stop_near_misses_are_refused(model):
    with pytest.raises(ValueError, match="stop"):  # a stop with no place is no goal
        understand(model, "make a stop", world("default"))
    with pytest.raises(UnknownWordError):  # "make" is still no verb of its own
        understand(model, "make a box near the chair", world("default"))


# 3. "until" for "to", before an object, a distance, or "here"
def test_until_as_to(model):
    assert explicit(model, "drive until the green box") == {go("green_box")}
    assert explicit(model, "look at the red box and then go until it") == {face("red_box", 1), go("red_box", 2)}
    same_as(model, "go until 1 m in front of the sink", "go 1 m in front of the sink", "kitchen")
    assert explicit(model, "touch the red box and then come back until here") == {touch("red_box", 1),
                                                                                go(START, 2)}
    assert "ignored: 'until'" in reported(model, "touch the red box and then come back until here")


def test_until_a_clause_is_still_refused(model):
    with pytest.raises(UnknownWordError, match="until"):
        understand(model, "go forward until you see the red box", world("default"))


# 4. a reflexive "you": "bring you to X" is "go to X", "turn you to X" is "turn to X"
def test_reflexive_you(model):
    assert explicit(model, "bring you behind the blue crate") == {go("blue_crate"),
                                                                  side("blue_crate", "back", "viewer")}
    assert "read 'bring you' as 'go'" in reported(model, "bring you behind the blue crate")
    assert explicit(model, "turn you to the yellow chair") == {face("yellow_chair")}
    same_as(model, "bring you 1 m from the green box", "go 1 m from the green box")


def test_bring_you_an_object_is_not_going(model):
    with pytest.raises(ValueError):  # "bring you the red box": bringing something, not going anywhere
        understand(model, "bring you the red box", world("default"))


# 5. verb-final and modal word order
def test_verb_final_order(model):
    assert explicit(model, "you must to the sink drive", "kitchen") == {go("white_sink")}
    assert explicit(model, "first to the fridge drive, then the red box touch", "kitchen") == \
        {go("white_fridge", 1), touch("red_box", 2)}
    assert explicit(model, "drive to the sink and there the sink face", "kitchen") == {go("white_sink"),
                                                                                      face("white_sink")}
    assert explicit(model, "please the green can on the shelf put", "m_kitchen") == {
        Constraint("holding", "gripper", "green_can", "terminal", "active", None, 1),
        Constraint("on", "green_can", "black_shelf", "terminal", "active", None, 2)}
    assert "read 'to the sink drive' as 'drive to the sink'" in reported(model, "you must to the sink drive", "kitchen")


def test_a_verb_inside_the_clause_is_not_moved(model):
    with pytest.raises(ValueError):  # the last word is no verb: nothing to move, refused as typed
        understand(model, "to the sink drive the red box", world("kitchen"))


# 6. verbless stages after stage markers
def test_verbless_stages_with_ordinals(model):
    assert explicit(model, "first to the sink, then to the fridge, then back to the start", "kitchen") == \
        {go("white_sink", 1), go("white_fridge", 2), go(START, 3)}


def test_verbless_without_a_stage_marker_is_refused(model):
    with pytest.raises(ValueError):
        understand(model, "to the sink to the fridge", world("kitchen"))


# 7. bare negation
def test_bare_negation(model):
    same_as(model, "go to the sink, but not touch the red chair", "go to the sink, but don't touch the red chair",
            "kitchen")
    same_as(model, "go to the fridge, not drive over the green bottle",
            "go to the fridge without touching the green bottle", "kitchen")
    assert explicit(model, "go to the hammer but not pass over the pipe", "yard") == {go("yellow_hammer"),
                                                                                      avoid("black_pipe")}
    assert explicit(model, "go to the sink but don't pass near of the bottle", "kitchen") == {go("white_sink"),
                                                                                              avoid("green_bottle")}


def test_a_bare_not_with_nothing_to_negate_is_refused(model):
    with pytest.raises(ValueError, match="not"):
        understand(model, "go to the sink not", world("kitchen"))


# 8. distances: "D distance", "minimum D", a decimal comma, a distance after its place
def test_learners_distances(model):
    assert explicit(model, "keep 1 m distance from the blue crate and go to the green box") == \
        {avoid("blue_crate", 1.0), go("green_box")}
    assert explicit(model, "keep away from the yellow chair minimum 80 cm and go to the red box") == \
        {avoid("yellow_chair", 0.8), go("red_box")}
    assert explicit(model, "go to the green box, keep all the time 1 m distance from the blue crate") == \
        {avoid("blue_crate", 1.0), go("green_box")}
    same_as(model, "go near the small box, 0,4 m", "go 0.4 m from the small box", "living")
    same_as(model, "go in front of the couch, 1 m distance", "go 1 m in front of the couch", "living")
    same_as(model, "put you in front of the couch, at 1 metre more or less",
            "go about 1 metre in front of the couch and face it", "living")


def test_a_decimal_comma_before_a_unit(model):
    same_as(model, "go 0,5 m from the red box", "go 0.5 m from the red box")
    same_as(model, "go 1,25m from the red box", "go 1.25m from the red box")
    assert "read '0,5' as '0.5'" in reported(model, "go 0,5 m from the red box")
    # three digits after the comma may be thousands (1,000 m): refused as before; no unit: refused
    with pytest.raises(DistanceError, match="comma"):
        understand(model, "go 1,000 m from the red box", world("default"))
    with pytest.raises(DistanceError, match="comma"):
        understand(model, "go 1,5 from the red box", world("default"))


# 9. run-together scene words
def test_run_together_words_split_where_the_split_grounds(model):
    assert explicit(model, "go to the greenbox") == {go("green_box")}
    assert "read 'greenbox' as 'green box'" in reported(model, "go to the greenbox")
    assert explicit(model, "touch the yellowchair") == {touch("yellow_chair")}
    with pytest.raises(UnknownWordError, match="purplebox"):  # no purple box in the scene: not split
        understand(model, "go to the purplebox", world("default"))
    # a word of an object's name run together with a noun: that object ("woodtable": wood_table)
    assert explicit(model, "go to the woodtable", "m_kitchen") == {go("wood_table")}
    assert "read 'woodtable' as naming wood_table (a word of its name)" in reported(model, "go to the woodtable",
                                                                                   "m_kitchen")
    with pytest.raises(UnknownWordError, match="woodchair"):  # no wooden chair: refused
        understand(model, "go to the woodchair", world("m_kitchen"))
    assert compound_readings("redbox", frozenset({"red", "box"})) == ("red box",)
    # every split into two known words is a reading; the front end keeps only those that ground
    assert set(compound_readings("redbox", frozenset({"red", "box", "re", "dbox"}))) == {"red box", "re dbox"}
    assert compound_readings("box", frozenset({"bo", "x"})) == ()


# 10. a few words of the learner's first language, from the lexicon's table
def test_first_language_words(model):
    assert explicit(model, "go to the Kühlschrank", "kitchen") == {go("white_fridge")}
    assert "read 'kühlschrank' as 'fridge'" in reported(model, "go to the Kühlschrank", "kitchen")
    assert explicit(model, "go to the mesa negra", "kitchen") == {go("black_counter")}
    assert explicit(model, "touch the caja roja, por favor") == {touch("red_box")}
    assert "ignored: 'por favor'" in reported(model, "touch the caja roja, por favor")
    assert explicit(model, "go to the chaise jaune, s'il vous plaît") == {go("yellow_chair")}
    assert explicit(model, "go to the blue Kiste bitte") == {go("blue_crate")}


def test_first_language_words_are_listed_never_guessed(model):
    words, _ = learner_tables(load_lexicon())
    assert words["tisch"] == ("table", "German") and words["nevera"] == ("fridge", "Spanish")
    assert words["évier"] == ("sink", "French")
    with pytest.raises(UnknownWordError, match="schrank"):  # not in the table: an unknown word
        understand(model, "go to the Schrank", world("kitchen"))


# 11. "in" a table, a shelf or the floor (Spanish "en"): only "on" can be meant; a box stays a container
def test_in_a_surface_is_on_it(model):
    hold = Constraint("holding", "gripper", "blue_block", "terminal", "active", None, 1)
    assert explicit(model, "put the blue block in the shelf", "m_kitchen") == {
        hold, Constraint("on", "blue_block", "black_shelf", "terminal", "active", None, 2)}
    assert "read 'in' as 'on'" in reported(model, "put the blue block in the shelf", "m_kitchen")
    same_as(model, "take the red cup and leave it in the white counter",
            "take the red cup and leave it on the white counter", "m_kitchen")


def test_in_a_container_is_still_refused(model):
    with pytest.raises(ValueError, match="containers are not modelled"):
        understand(model, "put the blue block in the red box", world("m_kitchen"))


# 12. a closing "stop at D": the distance of the one place gone to; with several stages, refused
def test_a_closing_stop_at_a_distance(model):
    # the register's reading of a closing "stop at D" (language.register_forms) comes first: SPEC's
    # "go to X and stop D from it", both places kept (the end region is the distance's)
    same_as(model, "go to the bottle but not touch it, stop at 30 centimetres",
            "go to the bottle but don't touch it and stop 30 centimetres from it", "kitchen")
    # with several stages the closing stop is the last clause's ("it": the fridge), reported
    g = understand(model, "go to the sink and then face the fridge, stop at 50 cm", world("kitchen"))
    assert {(c.expression, c.distance) for c in g.constraint_set if c.child == "white_fridge" and c.stage == 2
            and c.relation == "proximity"} == {("active", 0.75), ("inverted", 0.25)}  # SPEC 8.1: D +- 0.25 m
    assert {"typed": "stop at 50 cm", "read": "stop 50 cm from it"} in g.extra["corrections"]


# 13. distances in words, "far of X, minimum D", two describing words after the noun
def test_more_word_orders(model):
    assert explicit(model, "go to the green box but stay lejos of the chair, minimum one meter") == \
        {go("green_box"), avoid("yellow_chair", 1.0)}
    same_as(model, "go near the green box, half a metre", "go half a metre from the green box")
    assert explicit(model, "touch the box big yellow", "living") == {touch("big_box")}
    assert explicit(model, "go to the small box and then the big", "living") == {go("small_box", 1), go("big_box", 2)}
    with pytest.raises(ValueError):  # "the big" with no noun named before it: refused
        understand(model, "go to the big", world("living"))


# 14. an object's posture says where it is; "and stop after(wards)" ends the stage
def test_posture_and_stop_after(model):
    assert explicit(model, "go to the white chair that stands near the black table", "living") == {go("white_chair")}
    with pytest.raises(UnknownWordError, match="stands"):  # no place after it: nothing to read
        understand(model, "go to the white chair that stands", world("living"))
    assert explicit(model, "drive between the two cones and stop afterwards", "yard") == {
        Constraint("between", "base", "orange_cone", "once", "active", child2="orange_cone_2")}


# 15. function words of the first language's grammar
def test_colour_and_degree_wording(model):
    assert explicit(model, "go to the box of color green") == {go("green_box")}
    assert explicit(model, "go to the box of red colour") == {go("red_box")}
    assert explicit(model, "go to the yellow coloured chair") == {go("yellow_chair")}
    same_as(model, "touch the more small box", "touch the smaller box", "living")
    same_as(model, "go to the most near box", "go to the nearest box", "living")
    with pytest.raises(ValueError):  # "more" with no adjective the lexicon grades: refused
        understand(model, "go to the more red box", world("default"))


def test_subject_you_and_infinitives(model):
    assert explicit(model, "go to the red box and then you touch it") == {go("red_box", 1), touch("red_box", 2)}
    same_as(model, "go to the red box without to touch the blue crate",
            "go to the red box without touching the blue crate")
    same_as(model, "go to the red box and not to touch the blue crate",
            "go to the red box and don't touch the blue crate")
    assert explicit(model, "turn to see the yellow chair") == {face("yellow_chair")}
    same_as(model, "go to the red box, but without touching the chair", "go to the red box without touching the chair")
    same_as(model, "approach you to the yellow chair", "go to the yellow chair")


def test_rewritten_words_keep_the_normalisers_rules(model):
    # the rewrite gives "without coming near X": the normaliser's avoidance reading, never going near X
    assert explicit(model, "drive to the red box, without to come near the blue crate") == {go("red_box"),
                                                                                            avoid("blue_crate")}


def test_at_a_distance_of(model):
    same_as(model, "stand in front of the green box at a distance of 1 m", "stand 1 m in front of the green box")
    # "at a distance of" with nothing to measure from is still refused
    with pytest.raises(ValueError):
        understand(model, "stand at a distance of 1 m", world("default"))


# 16. more side orders: "in front to X", "behind to X", "the side left of X", "before X" as a place
def test_side_orders_and_before_as_a_place(model):
    same_as(model, "go in front to the red box", "go in front of the red box")
    same_as(model, "go behind to the blue crate", "go behind the blue crate")
    same_as(model, "go to the side left of the red box", "go to the left side of the red box")
    same_as(model, "stop before the sink", "stop in front of the sink", "kitchen")
    same_as(model, "go 1 m before the green box", "go 1 m in front of the green box")
    # "before" of time keeps its meaning; "before" after an object is no place: refused
    assert explicit(model, "face the yellow chair before going to the red box") == {face("yellow_chair", 1),
                                                                                    go("red_box", 2)}
    with pytest.raises(ValueError):
        understand(model, "go to the red box before the chair", world("default"))
