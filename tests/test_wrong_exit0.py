"""Answers that were refused or meant something other than what was said, fixed (SPEC 8.4, 9.6, 9.8).

- A courtesy word before an article-less manipulation clause ("please take red cup", "pls grab
  green can", "kindly put blue block on shelf") was refused as "take ... is not supported" while
  "take red cup" and "please take the red cup" picked the cup up: courtesy adds nothing (8.4).
- "please take red cup to counter" was read as the object "please take red cup" put on the
  counter (the words before the noun taken as describing words), then refused.
"""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.symbols import Constraint

from helpers import hold, on, world

KITCHEN = "tests/data/cases/scenes/m_kitchen.yaml"


def explicit(model, text, path=KITCHEN):
    g = understand(model, text, world(path))
    assert g.question is None
    return {c for c in g.constraint_set if not c.is_implicit_collision}


@pytest.mark.parametrize("text", ["please take red cup", "pls take red cup", "plz take red cup",
                                  "kindly take red cup", "please pick up red cup", "please grab red cup",
                                  "could you please take red cup", "please go get red cup"])
def test_courtesy_before_an_article_less_pick_up(model, text):
    assert explicit(model, text) == {hold("red_cup")}


@pytest.mark.parametrize("text", ["pls grab green can", "please grab green can"])
def test_courtesy_before_grab(model, text):
    assert explicit(model, text) == {hold("green_can")}


@pytest.mark.parametrize("text", ["kindly put blue block on shelf", "please put blue block on shelf",
                                  "pls put blue block on shelf"])
def test_courtesy_before_an_article_less_put(model, text):
    assert explicit(model, text) == {hold("blue_block", 1), on("blue_block", "black_shelf", 2)}


@pytest.mark.parametrize("text", ["please take red cup to counter", "pls bring red cup to counter"])
def test_courtesy_before_an_article_less_bring(model, text):
    assert explicit(model, text) == {hold("red_cup", 1), on("red_cup", "white_counter", 2)}


def test_courtesy_in_a_later_stage(model):
    assert explicit(model, "please put red cup on counter then pls grab green can") == {
        hold("red_cup", 1), on("red_cup", "white_counter", 2), hold("green_can", 3)}


def near(x, y, stage=None):
    return Constraint("proximity", x, y, "terminal", "active", None, stage)


@pytest.mark.parametrize("text", ["take red cup to white counter, put near the green can",
                                  "bring red cup to white counter and put it by the green can"])
def test_a_put_refining_where_a_carried_object_goes_is_one_placement(model, text):
    # (with "then" between, the two placements stay stages as said: SPEC 8.2, test_manipulation_wording)
    """The can rests on the counter: the put says where on the counter the cup goes; setting it down,
    picking it up again and placing it again are stages nobody asked for (s3_mandarin mandarin-66)."""
    assert explicit(model, text) == {hold("red_cup", 1), near("red_cup", "green_can", 2)}


def test_a_put_off_the_carried_to_surface_keeps_its_stages(model):
    """The chair stands on the floor, not on the counter: the two places are two placements, as said."""
    assert explicit(model, "take red cup to white counter, put it near the yellow chair") == {
        hold("red_cup", 1), on("red_cup", "white_counter", 2), hold("red_cup", 3), near("red_cup", "yellow_chair", 4)}


def test_the_carried_to_surface_named_by_a_name_word_is_used(model):
    """"wood" names wood_table only; the surface the block is carried to counts as used (SPEC 9.6)."""
    assert explicit(model, "bring the blue block to the wood table and put it next to the red cup") == {
        hold("blue_block", 1), near("blue_block", "red_cup", 2)}


@pytest.mark.parametrize("text", ["drop cup", "drop the red cup", "release the red cup", "let go of the red cup"])
def test_letting_go_of_an_object_not_held_is_refused(model, text):
    """Nothing is held: "drop the cup" was read as "put the cup down", which picked the cup up and set
    it back on the table it rests on, an exit 0 that pretends (blind10 gamer-69)."""
    from drake_dcg.inference.manipulation_language import ManipulationError

    with pytest.raises(ManipulationError, match="red_cup is not held"):
        understand(model, text, world(KITCHEN))


def test_letting_go_of_the_held_object_and_putting_down_stay(model):
    assert explicit(model, "pick up the red cup then drop the cup") == {hold("red_cup", 1),
                                                                      on("red_cup", "wood_table", 2)}
    assert explicit(model, "put the red cup down") == {hold("red_cup", 1), on("red_cup", "wood_table", 2)}
    assert explicit(model, "drop the red cup on the shelf") == {hold("red_cup", 1), on("red_cup", "black_shelf", 2)}
