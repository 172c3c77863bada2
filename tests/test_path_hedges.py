"""Wrong exit-0 answers the session-3 first-sight probes found, each now refused or read right.

- "on the way" is a hedge only when something of the answer holds along the way: "steer clear of
  the chair on the way" went away from the chair at the end, the hedge dropped (SPEC 9.6);
- "on blue brick" (no article, a terse typist's "yellow_block on blue_block") went near both
  objects: the robot never stands on an object, with or without the article.
"""
from __future__ import annotations

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.inference.nothing_dropped import PathHedgeError, PlaceOnObjectError
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

SCENE = "tests/data/cases/scenes/m_kitchen.yaml"


@pytest.fixture(scope="module")
def world():
    return WorldModel.from_scene(load_scene(SCENE))


def explicit(model, world, text):
    return {c for c in understand(model, text, world).constraint_set if not c.is_implicit_collision}


def test_steer_clear_on_the_way_holds_along_the_path(model, world):
    got = explicit(model, world, "touch the white counter, steer clear of the yellow chair on the way")
    assert got == {Constraint("contact", "gripper", "white_counter", "terminal", "active"),
                   Constraint("proximity", "base", "yellow_chair", "path", "inverted")}


@pytest.mark.parametrize("text", ["go to the shelf, go away from the yellow chair on the way",
                                  "go to the shelf, go near the chair on the way",
                                  "go to the shelf the whole way"])
def test_a_path_hedge_with_nothing_along_the_path_is_refused(model, world, text):
    with pytest.raises(PathHedgeError, match="along the way"):
        understand(model, text, world)


@pytest.mark.parametrize("text", ["go to the shelf and don't touch the yellow chair on the way",
                                  "go to the shelf, keep away from the chair on the way"])
def test_a_path_hedge_beside_a_path_requirement_is_skipped(model, world, text):
    g = understand(model, text, world)
    assert "on the way" in g.extra["ignored"]
    assert any(c.window == "path" and c.child == "yellow_chair" for c in g.constraint_set)


def test_on_an_object_without_article_is_not_a_place_for_the_base(model, world):
    with pytest.raises(PlaceOnObjectError, match="put the"):
        understand(model, "go to yellow block on blue block", world)
    # verbless, it is the notation for putting it there (SPEC 9.8; manipulation_language / terse_forms)
    g = understand(model, "yellow_block on blue_block", world)
    assert {c for c in g.constraint_set if not c.is_implicit_collision} == {
        Constraint("holding", "gripper", "yellow_block", "terminal", "active", None, 1),
        Constraint("on", "yellow_block", "blue_block", "terminal", "active", None, 2)}
