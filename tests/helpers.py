"""What the front-end test modules share: the repository's scenes as worlds, an instruction grounded
through the front end (inference.front_end.understand) and what it reports, and the constraints
of SPEC 8 written out. Each helper asserts that no question was asked where an answer is the point."""
from __future__ import annotations

from pathlib import Path

from drake_dcg.inference.front_end import notes, understand
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

REPO = Path(__file__).resolve().parent.parent
SCENES = REPO / "tests" / "data" / "cases" / "scenes"


def world(scene: str) -> WorldModel:
    """A scene of tests/data/cases/scenes by its name ("m_kitchen"), or a scene file by its path
    from the repository's root ("sdf/scenes/yard.yaml"), as a fresh world."""
    path = REPO / scene if scene.endswith(".yaml") else SCENES / f"{scene}.yaml"
    return WorldModel.from_scene(load_scene(path))


def explicit_of(grounding) -> set[Constraint]:
    """A grounding's constraints without the implicit collision ones."""
    return {c for c in grounding.constraint_set if not c.is_implicit_collision}


def grounded(model, text: str, scene: str = "default"):
    """`text` grounded on `scene`; an answer, not a question."""
    g = understand(model, text, world(scene))
    assert g.question is None, g.question
    return g


def explicit(model, text: str, scene: str = "default") -> set[Constraint]:
    """The explicit constraints `text` grounds to on `scene`."""
    return explicit_of(grounded(model, text, scene))


def same_as(model, typed: str, plain: str, scene: str = "default") -> set[Constraint]:
    """`typed` grounds to exactly the set of the plain wording `plain` (implicit constraints too);
    returns its explicit constraints."""
    w = world(scene)
    g, p = understand(model, typed, w), understand(model, plain, w)
    assert g.question is None and p.question is None, (g.question, p.question)
    assert g.constraint_set == p.constraint_set, (typed, plain)
    return explicit_of(g)


def reported(model, text: str, scene: str = "default") -> list[str]:
    """What the front end says it changed in `text` (inference.front_end.notes), one line each."""
    return notes(understand(model, text, world(scene)))


def ignored(model, text: str, scene: str = "default") -> list[str]:
    """The phrases the front end listed as ignored in `text`."""
    return list(grounded(model, text, scene).extra["ignored"])


# --------------------------------------------------------------------------- SPEC 8's constraints

def go(x, stage=None, d=None):
    """Be near x (within d) at the end."""
    return Constraint("proximity", "base", x, "terminal", "active", d, stage)


def face(x, stage=None):
    return Constraint("orientation", "base", x, "terminal", "active", None, stage)


def touch(x, stage=None):
    return Constraint("contact", "gripper", x, "terminal", "active", None, stage)


def hold(x, stage=None):
    return Constraint("holding", "gripper", x, "terminal", "active", None, stage)


def on(x, y, stage=None):
    return Constraint("on", x, y, "terminal", "active", None, stage)


def avoid(x, d=None, stage=None):
    """Stay away from x (at least d) all along the path."""
    return Constraint("proximity", "base", x, "path", "inverted", d, stage)
