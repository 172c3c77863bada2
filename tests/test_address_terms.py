"""Calls and address terms around a request ("well hey there sugar, go to the fridge", "go to the
sink, buddy", "go to the fridge, good boy") name the robot, not a goal (SPEC 9.4's words that add
no goal): they are skipped and reported, and the framing after them is framing again."""
from __future__ import annotations

from pathlib import Path

import pytest

from drake_dcg.inference.front_end import understand
from drake_dcg.language.errors import InstructionError
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

REPO = Path(__file__).resolve().parent.parent
FRIDGE = {Constraint("proximity", "base", "white_fridge", "terminal", "active")}


@pytest.fixture(scope="module")
def kitchen():
    return WorldModel.from_scene(load_scene(REPO / "sdf" / "scenes" / "kitchen.yaml"))


def explicit(g):
    return {c for c in g.constraint_set if not c.is_implicit_collision}


@pytest.mark.parametrize("text, ignored", [
    ("well hey there sugar, go to the fridge", {"well", "sugar"}),
    ("listen buddy, go to the fridge", {"listen buddy"}),
    ("honey could you go to the fridge", {"honey"}),
    ("go to the fridge, sweetie", {"sweetie"}),
    ("y'all go to the fridge", {"y'all"}),
])
def test_address_terms_are_skipped_and_reported(model, kitchen, text, ignored):
    g = understand(model, text, kitchen)
    assert explicit(g) == FRIDGE
    assert ignored <= set((g.extra or {}).get("ignored", [])), g.extra


@pytest.mark.parametrize("text", ["go to the fridge, good boy", "go to the fridge there's a good boy"])
def test_praise_after_the_request_is_courtesy(model, kitchen, text):
    assert explicit(understand(model, text, kitchen)) == FRIDGE


def test_an_address_term_never_stands_for_the_request(model, kitchen):
    # nothing but calls: no goal is invented
    with pytest.raises(InstructionError):
        understand(model, "hey there sugar", kitchen)
