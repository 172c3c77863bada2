"""Issue 21: everyday spoken repairs and afterthoughts (drake_dcg.language.everyday_forms), one family
per test, through the front end with the shipped model on the repository's scenes: the grounded set
is what the plain wording gives, the replaced words are listed as ignored, every reading is reported,
and the near misses stay refused (never an exit 0 that means something else). The sentences are new
ones of each construction, not the blind12 / blind13 probes' own."""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.inference.errors import GroundingError
from drake_dcg.language.errors import InstructionError

from helpers import explicit, face, go, hold, ignored, on, reported, same_as, touch, world


def refused(model, text: str, scene: str = "default") -> None:
    with pytest.raises((InstructionError, GroundingError)):
        g = understand(model, text, world(scene))
        if g.question is not None:  # a question is not an answer either
            raise InstructionError(text)


# 1. self-corrections with "actually" / "nah" between two noun phrases
def test_actually_between_noun_phrases_keeps_the_later_one(model):
    assert same_as(model, "touch the green box, actually the blue crate", "touch the blue crate") == {
        touch("blue_crate")}
    assert "the green box, actually" in ignored(model, "touch the green box, actually the blue crate")
    assert explicit(model, "face the barrel nah the pipe", "yard") == {face("black_pipe")}
    # in the middle of a request, and "one" takes the noun it corrects
    assert explicit(model, "put the red cup, actually the blue block, on the black shelf", "m_kitchen") == {
        hold("blue_block", 1), on("blue_block", "black_shelf", 2)}
    # "one" takes the corrected noun: "the purple cone", which the yard has not, is refused
    refused(model, "go to the orange cone actually the purple one", "yard")


def test_actually_elsewhere_stays_a_hedge(model):
    # inside a clause it is a hedge, never a correction
    assert same_as(model, "put your gripper near the red box but don't actually touch it",
                   "put your gripper near the red box but don't touch it")
    assert explicit(model, "actually go to the red box") == {go("red_box")}
    assert explicit(model, "go to the red box actually") == {go("red_box")}


# 2. a marker before a verb replaces the clause it ends
def test_a_repair_before_a_verb_replaces_the_clause(model):
    assert same_as(model, "touch the red box hang on ok actually touch the green box", "touch the green box") == {
        touch("green_box")}
    assert "touch the red box hang on ok actually" in ignored(
        model, "touch the red box hang on ok actually touch the green box")
    # only the clause the marker ends: an earlier stage stays
    assert explicit(model, "go to the blue crate then face the red box, actually face the green box") == {
        go("blue_crate", 1), face("green_box", 2)}


# 3. interruptions
def test_a_leading_interruption_is_ignored_and_said_so(model):
    assert explicit(model, "hold on guys, ok go to the yellow chair") == {go("yellow_chair")}
    assert "hold on guys, ok" in ignored(model, "hold on guys, ok go to the yellow chair")


def test_an_interruption_between_noun_phrases_is_a_correction(model):
    assert explicit(model, "face the red box hang on sorry yes the green box") == {face("green_box")}


def test_an_interruption_with_nothing_clear_after_it_stays_refused(model):
    # "hang on" and then neither a noun phrase nor a verb: no reading is clear
    refused(model, "go to the red box hang on kids ok and the green box too")


# 4. afterthought descriptions
def test_the_adjective_one_after_a_noun_describes_it(model):
    assert same_as(model, "touch the table, the black one", "touch the black table", "living") == {
        touch("black_table")}
    assert "read 'the table, the black one' as 'the black table'" in reported(
        model, "touch the table, the black one", "living")
    assert explicit(model, "go to the box the big one", "living") == {go("big_box")}


def test_the_one_near_after_a_noun_is_its_place(model):
    typed = "go to the white chair, the one near the black table"
    got = same_as(model, typed, "go to the white chair near the black table", "living")
    assert len(got) == 1 and next(iter(got)).child in ("white_chair", "white_chair_2")
    assert "read 'the white chair, the one near' as 'the white chair near'" in reported(model, typed, "living")
    # without the comma the words are left as typed (refused as before)
    refused(model, "go to the white chair the one near the black table", "living")


def test_an_afterthought_that_fits_no_object_stays_refused(model):
    # there is no red chair: the afterthought's colour is kept and the phrase names nothing
    refused(model, "go to the chair, the red one", "living")
    # a description that contradicts the phrase ("the blue box" is not red) is never dropped
    refused(model, "touch the blue crate, the red one")


# 6. clause repairs with the lexicon's self-correction markers
def test_i_mean_before_a_verb_replaces_the_clause(model):
    typed = "touch the blue crate i mean go to the blue crate"
    assert same_as(model, typed, "go to the blue crate") == {go("blue_crate")}
    assert "touch the blue crate i mean" in ignored(model, typed)
    assert explicit(model, "go to the red box, then face the yellow chair no wait face the green box") == {
        go("red_box", 1), face("green_box", 2)}


# 7. "once you have done that" between two requests is "then"
def test_once_you_have_done_that_is_a_stage_marker(model):
    typed = "go to the green box first, and when you have done that, face the red box"
    assert same_as(model, typed, "go to the green box first, and then face the red box") == {
        go("green_box", 1), face("red_box", 2)}
    assert "read 'when you have done that' as 'then'" in reported(model, typed)
    assert explicit(model, "touch the red box and after you've finished go to the yellow chair") == {
        touch("red_box", 1), go("yellow_chair", 2)}


def test_once_you_have_done_that_without_a_request_after_it_stays_refused(model):
    refused(model, "go to the green box once you have done that")


# 8. negated tries
def test_do_not_attempt_to_is_do_not(model):
    typed = "go to the red box, do not try to touch the green box"
    assert same_as(model, typed, "go to the red box, do not touch the green box")
    assert "read 'do not try to touch' as 'do not touch'" in reported(model, typed)
    assert same_as(model, "touch the yellow hammer; don't attempt to lift it", "touch the yellow hammer; don't lift it",
                   "yard") == {touch("yellow_hammer")}

