""""the thing on the table": an object described by the surface it rests on (SPEC 9.8's rests_on).

Section 4's relations between objects have no "on"; scenes of schema 3 do (`rests_on`). A
noun phrase "X on Y" (Y a surface some objects rest on; not "on your left", "on the left of")
picks among the objects resting on Y the ones X describes: X is grounded by the model in the
scene of those objects alone, so its colour, size and type words pick among them as usual. One
object is the answer; several are SPEC 9.7's question (the model's AmbiguousReferenceError, with
the candidates resting on Y); an answer fixes X (drake_dcg.inference.choices) and is grounded in
the whole scene.

`resting_on_grounder(ground)` wraps a grounder of "go to NP" texts (what the manipulation
reader asks) with this reading; other texts, and phrases whose Y is no such surface, are
grounded as before.
"""
from __future__ import annotations

import re
from dataclasses import replace

from drake_dcg.inference.errors import NoReferentError
from drake_dcg.symbols import FLOOR, START

_NP_ON = re.compile(r"^go to (?P<x>(?:the|a|an|that|this) [a-z ]+?) (?:on top of|on) (?P<y>(?:the|a|an|that) .+)$")
_NOT_A_SURFACE = re.compile(r"^(?:the|a|an|that) (?:left|right|front|back|side|way)\b|^your\b")
_PLACE_WORDS = re.compile(r"\b(?:on|near|by|beside|behind|next|left|right|front|of|to|from|in|and|or|which|that is)\b")


def _one_object(g) -> str | None:
    names = {c.child for c, _ in g.constraints if c.relation == "proximity" and c.expression == "active"
             and c.child not in (START, FLOOR)}
    return next(iter(names)) if len(names) == 1 and len(g.alternative_sets) == 1 else None


def resting_on_grounder(ground):
    """`ground(model, text, world)` with "go to X on Y" read as X among the objects resting on Y;
    its `used` lists the phrases it read so."""

    def grounded(model, text: str, world):
        from drake_dcg.inference.choices import current

        m = _NP_ON.match(text)
        if m is None or _NOT_A_SURFACE.match(m.group("y")) or _PLACE_WORDS.search(m.group("x").split(" ", 1)[1]):
            return ground(model, text, world)
        if current().object_for(m.group("x")) is not None:  # an answer fixed X: ground it in the whole scene
            grounded.used.append(m.group("x"))
            return ground(model, f"go to {m.group('x')}", world)
        if m.group("y").split(" ", 1)[1] in ("floor", "ground"):  # SPEC 9.8: the floor, a surface
            resting = tuple(o for o in world.objects if o.rests_on is None)
        else:
            try:
                y = _one_object(ground(model, f"go to {m.group('y')}", world))
            except ValueError:
                y = None
            resting = tuple(o for o in world.objects if y is not None and o.rests_on == y)
        if not resting:
            return ground(model, text, world)
        grounded.used.append(m.group("x"))
        try:
            return ground(model, f"go to {m.group('x')}", replace(world, objects=resting))
        except NoReferentError:
            raise NoReferentError(f"'{m.group('x')} on {m.group('y')}' fits no object of the scene: of what rests "
                                  f"there ({', '.join(o.name for o in resting)}) none is {m.group('x')}",
                                  m.group("x")) from None

    grounded.used = []
    return grounded
