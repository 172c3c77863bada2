"""Where a put's place phrase is a measured or second place: the base's place wording, X as its point.

SPEC 9.8 reads "put X next to / left of / behind Y" as the base's side phrase with the object
placed as the point (proximity(X, Y) and side(X, Y, ...)). People put measures and second places
after the object the way they do after "go" (issue 20's probes):

- "put the cup 50 cm in front of the wood table", "put the block about a yard in front of the
  shelf", "put the can 1 m from the counter": the phrase after the object is grounded as the
  base's place ("go 50 cm in front of the wood table", SPEC 8.1's band and 9.1's side) by the
  DCG and inference.places, and each constraint's parent becomes X;
- "on the floor, at the left of the wood table", "on the floor 50 cm in front of the table",
  "to the floor by the red box": the floor is no object a place can describe, so the second place
  is X's place; every landmark it is measured from must stand on the floor (else X, placed by it,
  would rest on that landmark's surface, not on the floor: refused naming both);
- "on the wood table, at least 20 cm away from the red cup": a place that keeps X away (only
  inverted relations) implies no surface, so on(X, S) stays and the away relation is added; a
  measured place near Y ("on the table 20 cm from the block") needs Y on S (the on() it implies
  is not written, SPEC 9.8), else it is refused naming both.

Only terminal proximity / side / between relations of the base can be re-parented; any other
grounding (a path requirement, a facing, several stages) is refused naming the phrase.
"""
from __future__ import annotations

import re
from dataclasses import replace

from drake_dcg.symbols import FLOOR, START, Constraint

# where a measured place begins after the object or the surface ("50 cm", "about a yard",
# "at least 20 cm away", "half a metre", "far from", "away from", "at the left of")
_NUMBER_WORDS = r"(?:a|one|two|three|half|half a|a half|a couple of)"
_UNITS = r"(?:m|cm|mm|metres?|meters?|centimet(?:re|er)s?|millimet(?:re|er)s?|yards?|foot|feet|ft|inch(?:es)?|in)"
_MEASURES = (r"^(?:(?:at|about|approximately|approx|roughly|around|some|just|only|maybe) )*"
             rf"(?:\d[\d.]*(?: ?{_UNITS})?\b|{_NUMBER_WORDS} {_UNITS}\b|(?:at least|no less than|no closer than|"
             r"at most|no more than|within) |(?:far|away|well away) from\b")
# a distance or an away place only: after a surface ("on the table 20 cm from the cup"), where a side
# ("on the counter to the left of the tin") is SPEC 9.7's attachment question (manipulation_forms)
MEASURED_ONLY = re.compile(_MEASURES + ")")
MEASURED = re.compile(_MEASURES + r"|(?:to|at|on) the (?:left|right)(?: hand)?(?: side)? of\b)")
_FLOOR_FIRST = re.compile(r"^(?:the )?(?:floor|ground),? (?P<rest>.+)$")
_PLACED = ("proximity", "side", "between")


class _Error(Exception):
    pass


def measured_place(text: str) -> bool:
    """Does a measured or away place begin `text` ("50 cm in front of ...", "at least 1 m from ...")?"""
    return bool(MEASURED.match(text))


def floor_second_place(place: str) -> str | None:
    """The place after "on the floor" ("the floor at the left of the table" -> "at the left of the
    table"), or None when the place is the floor alone or no floor."""
    m = _FLOOR_FIRST.match(place.strip())
    return m.group("rest").strip(" ,") if m else None


def split_surface(place: str) -> tuple[str, str] | None:
    """ "the wood table at least 20 cm away from the red cup" -> ("the wood table", "at least 20 cm
    away from the red cup"): a surface then a measured place; None when no measured place follows."""
    words = place.split()
    for k in range(1, len(words)):
        rest = " ".join(words[k:])
        if MEASURED_ONLY.match(rest):
            return " ".join(words[:k]).strip(" ,"), rest
    return None


def _as_base_place(text: str) -> str:
    """The place phrase as the base's: "at the left of" is "to the left of", "at 50 cm" is "50 cm",
    "D of Y" (Romance "à 20 cm de") is "D from Y"."""
    text = re.sub(r"^(?:at|on) the (left|right)((?: hand)?(?: side)?) of\b", r"to the \1\2 of", text)
    text = re.sub(r"^(left|right) of\b", r"to the \1 of", text)  # a put's "left of Y" ends there (SPEC 9.8)
    text = re.sub(r"\bhalf (?:a )?(?:metre|meter)\b|\b(?:a )?half (?:metre|meter)\b", "0.5 m", text)
    text = re.sub(rf"^((?:(?:about|approximately|approx|roughly|around|some) )*[\d.]+ ?{_UNITS}) (?:distance|away) from\b",
                  r"\1 from", text)  # "half metre distance from the table" (Indian English)
    text = re.sub(r"^at (?=\d|about|approx|roughly|around)", "", text)
    text = re.sub(rf"^((?:(?:about|approximately|approx|roughly|around|some) )*\d[\d.]* ?{_UNITS}) of\b", r"\1 from", text)
    return text


def object_place(ground, model, world, x: str, text: str, phrase: str):
    """The constraints of placing `x` at the place `text` (the base's place wording grounded by
    `ground(model, "go " + text, world)`, each constraint's parent made `x`) and the grounding.
    Raises ManipulationError (cannot-do) when the place grounds to anything but a terminal place."""
    from drake_dcg.inference.errors import ManipulationError

    g = ground(model, "go " + _as_base_place(text), world)
    if len(g.alternative_sets) > 1:
        raise ManipulationError("cannot-do", f"'{text}' leaves the choice of place to the robot; a put takes one "
                                f"place: say which", phrase)
    explicit = [c for c, _ in g.constraints if not c.is_implicit_collision]
    if not explicit or any(c.parent != "base" or c.window != "terminal" or c.relation not in _PLACED
                           or (c.stage or 1) != 1 or c.child in (START, None) for c in explicit):
        raise ManipulationError("cannot-do", f"'{text}' is not read as a place to put {x} at (it grounds to "
                                f"something other than a place beside objects): say 'next to' / 'left of' / "
                                f"'D from' an object", phrase)
    if any(c.child == x or c.child2 == x for c in explicit):
        raise ManipulationError("no-referent", f"'{text}' is {x} itself: a pronoun never refers to the object of "
                                f"its own clause", phrase)
    return [replace(c, parent=x) for c in explicit], g


def landmarks(cs: list[Constraint]) -> list[str]:
    """The objects a placement is measured from by relations that put X beside them (not away)."""
    return list(dict.fromkeys(y for c in cs if c.expression == "active" or c.relation == "side"
                              for y in (c.child, c.child2) if y not in (None, FLOOR, START)))


def check_on(world, x: str, surface: str, cs: list[Constraint], phrase: str) -> bool:
    """Whether on(x, surface) must be written beside `cs`: not when `cs` places x beside objects that
    stand on `surface` (SPEC 9.8: the on() they imply is not written); refused when one of them
    stands elsewhere. Only away relations ("at least 20 cm from Y") keep on() written."""
    from drake_dcg.inference.errors import ManipulationError

    near = landmarks(cs)
    if not near:
        return True
    for y in near:
        support = world.object(y).rests_on or FLOOR
        if support != surface:
            where = "the floor" if surface == FLOOR else surface
            stands = "the floor" if support == FLOOR else support
            raise ManipulationError("not-a-surface", f"{x} placed by {y} would rest on {stands}, where {y} stands, "
                                    f"not on {where}: say where on {where} (e.g. next to an object on {where})",
                                    phrase)
    return False
