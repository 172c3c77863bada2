"""Issue 21: request forms fresh probes showed refused though meant (drake_dcg.language.request_forms),
one family per test, through the front end with the shipped model on the repository's scenes: the
grounded set is what the plain English gives, every word dropped is listed as ignored and every
reading is reported, and each family's near misses stay refused (never an exit 0 that means
something else). The sentences are new ones of each construction, not the probes' own."""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import notes, understand
from drake_dcg.language.errors import InstructionError
from drake_dcg.symbols import Constraint

from helpers import explicit, go, grounded, hold, on, touch, world


def refused(model, text: str, scene: str) -> str:
    with pytest.raises(ValueError) as e:
        understand(model, text, world(scene)).answered()
    return str(e.value)


# 1. the support of "pick up / take X from Y" counts for the scene's name words (SPEC 9.6)
def test_pick_up_from_a_surface_named_by_a_name_word(model):
    assert explicit(model, "pick up the blue block from the wood table", "m_kitchen") == {hold("blue_block")}
    assert explicit(model, "take the red cup off the wood table", "m_kitchen") == {hold("red_cup")}
    # run together (German L1 compounds), then placed elsewhere
    assert explicit(model, "pick up the blue block from the woodtable and put it on the black shelf",
                    "m_kitchen") == {hold("blue_block", 1), on("blue_block", "black_shelf", 2)}
    assert "read 'woodtable' as naming wood_table (a word of its name)" in notes(
        grounded(model, "take the red cup from the woodtable", "m_kitchen"))


def test_a_support_the_object_is_not_on_stays_refused(model):
    """"wood" must name the object it is read as: the cup is not on the counter, the can not on the table."""
    assert "rests on wood_table" in refused(model, "pick up the red cup from the wood counter", "m_kitchen")
    with pytest.raises(ValueError):
        understand(model, "pick up the green can from the wood table", world("m_kitchen")).answered()


# 2. a material adjective of a name word ("wooden" of wood_table's "wood")
def test_wooden_reads_as_the_name_word_wood(model):
    assert explicit(model, "go to the wooden table", "m_kitchen") == {go("wood_table")}
    assert explicit(model, "pick up the red cup from the wooden table and put it on the white counter",
                    "m_kitchen") == {hold("red_cup", 1), on("red_cup", "white_counter", 2)}
    assert "read 'wooden' as naming wood_table (a word of its name)" in notes(
        grounded(model, "go to the wooden table", "m_kitchen"))


def test_wooden_without_a_wood_object_stays_refused(model):
    for text, scene in (("pick up the red cup from the wooden counter", "m_kitchen"),
                        ("go to the wooden table", "kitchen")):  # the kitchen's table is orange_table
        with pytest.raises(InstructionError):
            understand(model, text, world(scene)).answered()


# 3. after a touch, a negated push / knock / move of "it" is a caution about the touch
def test_a_caution_after_a_touch_is_ignored_and_reported(model):
    g = grounded(model, "touch the red ball with your gripper, dont push it away", "living")
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {touch("red_ball")}
    assert g.extra["ignored"] == ["dont push it away"]
    assert explicit(model, "tap the small box, don't move it too much", "living") == {touch("small_box")}
    g = grounded(model, "touch the green bottle with the gripper, but careful, not knock it over", "kitchen")
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {touch("green_bottle")}
    assert g.extra["speed"] == 0.5  # "careful" is still read (SPEC 9.4)
    assert "ignored: 'not knock it over'" in notes(g)


def test_pushing_that_is_not_a_caution_about_the_touch_stays_refused(model):
    for text in ("touch the red ball, dont push the small box",   # another object: not "it"
                 "go to the red ball, dont push it away",          # nothing touched
                 "touch the red ball, dont push it to the couch",  # a place after it
                 "touch the red ball and push it away"):           # not negated
        with pytest.raises(ValueError):
            understand(model, text, world("living")).answered()


# 4. a manipulation with "don't hit / knock X (over)" or "without touching X": X's implicit constraint
def test_a_negated_touch_of_another_object_while_moving_one(model):
    assert explicit(model, "pick up the red cup but dont hit the yellow chair", "m_kitchen") == {hold("red_cup")}
    g = grounded(model, "move the blue block to the black shelf, don't knock the red cup over", "m_kitchen")
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {
        hold("blue_block", 1), on("blue_block", "black_shelf", 2)}
    assert Constraint("contact", "robot", "red_cup", "path", "inverted") in g.constraint_set
    assert explicit(model, "take the green can off the counter and put it on the shelf, dont hit the chair",
                    "m_kitchen") == {hold("green_can", 1), on("green_can", "black_shelf", 2)}


def test_a_negated_touch_of_nothing_in_the_scene_stays_refused(model):
    with pytest.raises(ValueError) as e:  # 'the green chair' fits no object of the scene
        understand(model, "move the blue block to the shelf, dont hit the green chair", world("m_kitchen")).answered()
    assert "green chair" in str(e.value)


# 5. "and" before a negated touch after a verb that moves an object joins like "but"
def test_and_dont_touch_after_a_placing_joins_like_but(model):
    for text in ("put the red cup on the black shelf and dont touch the yellow chair",
                 "put the red cup on the black shelf but dont touch the yellow chair"):
        assert explicit(model, text, "m_kitchen") == {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}, text
    with pytest.raises(ValueError):  # a pronoun may be the object moved: not read
        understand(model, "pick up the red cup and dont touch it", world("m_kitchen")).answered()


# 6. "btwn" is a typing abbreviation (SPEC 9.5: a lexicon entry, not a correction)
def test_btwn_is_between(model):
    w = world("kitchen")
    assert understand(model, "go btwn the fridge and the sink", w).constraint_set == \
        understand(model, "go between the fridge and the sink", w).constraint_set
