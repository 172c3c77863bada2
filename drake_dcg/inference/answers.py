"""Reading a person's answer to a question (SPEC 9.7): "2", "the second one", "the red one",
"the one by the table", "your left", "its own left", "the one closest to the sink".

`Question.pick` (drake_dcg.inference.questions) tries, in order: a number or ordinal; an
option's own words or name; for a side, the frame the words say; a position; the option whose
words hold every content word; the option nearest the other object the words name. The
helpers here read the words; they know nothing of how the options were found.
"""
from __future__ import annotations

import math
import re

from drake_dcg.inference.describing import APART_M, FAR_WORDS, words_of


def normalised(answer: str) -> str:
    """Lower case, single spaces, no quotes or end punctuation; "left-hand" read as "left"."""
    text = re.sub(r"\s+", " ", answer.strip().lower().strip(" .!?\"'"))
    return re.sub(r"\b(left|right)[- ]hand(?: side)?\b", r"\1", text)


_VIEWER_CUE = re.compile(r"\b(?:your|yours|my|mine|viewer|from here|from where|from your|from my|as you see|"
                         r"as i see|as you look|as i look|as seen|as you are|the robot'?s)\b")
_OBJECT_CUE = re.compile(r"\b(?:its|it's|own|their|as it faces|as it sees|[a-z]+'s (?:own )?(?:left|right))\b")


def frame_of_answer(text: str, side: str) -> str | None:
    """The frame an answer to "by the left of X, do you mean its own left or yours?" says:
    "your left" / "as you see it" -> viewer; "its own left", "the sink's left" -> object;
    "your right (as you face it)" -> object (the other side as the viewer faces it)."""
    other = {"left": "right", "right": "left"}[side]
    sides = set(re.findall(r"\b(left|right)\b", text))
    viewer = bool(_VIEWER_CUE.search(re.sub(r"\b[a-z]+'s (?:own )?(?:left|right)\b", "", text)))
    obj = bool(_OBJECT_CUE.search(text))
    if viewer and obj:
        return "object" if sides == {side, other} else None
    if viewer:
        if sides <= {side}:
            return "viewer"
        return "object" if sides == {other} else None
    if obj:
        return "object" if sides <= {side} else None
    return None


def position_of(text: str) -> tuple[float, float] | None:
    """ "the one at (2.0, 1.0)", "2, 1": two numbers of an answer, as a position."""
    nums = re.findall(r"-?\d+(?:\.\d+)?", text)
    if len(nums) != 2:
        return None
    return float(nums[0]), float(nums[1])


ORDINALS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6, "seventh": 7,
            "eighth": 8, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8}
FILLER = frozenset("the a an one ones i mean meant it is that this please on by near next to at of as you see "
                   "look face facing option number no thing side yes ok okay go with want which from where are "
                   "in your you my me to the more than other away over there here from fine please".split())


SYNONYMS = {"lefthand": "left", "righthand": "right", "bigger": "big", "larger": "big", "smaller": "small",
            "tiny": "small", "huge": "big", "grey": "gray", "nearby": "nearer"}


def number_of(text: str, n: int) -> int | None:
    text = re.sub(r"\b(\d+)(?:st|nd|rd|th)\b", r"\1", text)
    words = [w for w in re.findall(r"[a-z0-9]+", text) if w not in ("the", "option", "number", "no", "one", "i",
                                                                      "mean", "meant", "want", "please", "pick",
                                                                      "choose", "take", "go", "with")
             or text.strip() == "one"]
    if len(words) != 1:
        return None
    w = words[0]
    if w.isdigit():
        return int(w)
    if w == "last":
        return n
    return ORDINALS.get(w)


LANDMARK_WORDS = frozenset({"by", "near", "next", "beside", "closest", "nearest", "closer", "nearer", "farthest",
                            "furthest", "farther", "further"})


def by_landmark(options, places, text: str):
    """ "the one closest to the table", "the chair near the ball", "the one farthest from the
    sink": the index of the option nearest (farthest) to the one object of the scene the words
    name, when it is clearly so (APART_M); None otherwise."""
    words = [SYNONYMS.get(w, w) for w in words_of(text)]
    if not places or not any(o.where for o in options) or not set(words) & LANDMARK_WORDS:
        return None
    far = bool(set(words) & FAR_WORDS)
    scene = {w for ws, _ in places for w in ws}
    own = set().union(*(o.words for o in options)) - scene  # the candidates' own words
    named = [w for w in words if w not in FILLER and w not in LANDMARK_WORDS and w not in own]
    if not named:
        return None
    hits = {p for ws, p in places if all(w in ws for w in named)}
    if len(hits) != 1:
        return None
    (lx, ly), = hits
    ds = sorted(((math.hypot(o.where[0] - lx, o.where[1] - ly), k) for k, o in enumerate(options)
                 if o.where is not None), reverse=far)
    if len(ds) >= 2 and abs(ds[0][0] - ds[1][0]) >= APART_M:
        return ds[0][1]
    return None
