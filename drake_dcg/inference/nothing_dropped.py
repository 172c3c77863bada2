"""SPEC 9.6 as an invariant: an answer uses every object phrase and every stated distance.

Checked on every answer before exit 0 (drake_dcg.inference.front_end.understand). The
DCG grounds each phrase on its own, so a verb phrase of a shape no example showed can
ground to a set that leaves one of the instruction's objects out ("red box pls, stay at
least 50cm from the red chair" stood still, "satisfied"): exit 0 with part of what was
said dropped, the worst defect. Here such an answer becomes exit 2 naming the phrase.

An object phrase is used when one of the objects it grounds to is the child of an
explicit constraint of the answer (any alternative), or when it is

- a landmark or exception inside another noun phrase (that phrase is checked instead);
- the opening noun phrase of "the big barrel: go near it" (its pronoun is checked);
- the object of a negated touch ("without touching X", "don't hit X"), whose whole
  meaning is the implicit constraint.

A distance is used when an explicit constraint carries it (or, for "about D", D +- 0.25 m).
"""
from __future__ import annotations

import re

from drake_dcg.language.errors import DroppedPhraseError, InstructionError
from drake_dcg.language.normalize import is_number
from drake_dcg.language.phrase import Phrase
from drake_dcg.lexicon import Lexicon

ABOUT_M = 0.25  # SPEC 8.1: "about D" is D give or take 0.25 m


def _touch_negated(vp: Phrase, parent: Phrase | None, lex: Lexicon) -> bool:
    """A touch verb phrase under "without" or a negation: its object names its implicit constraint."""
    verb = next((t.word for t in vp.tokens if t.tag in ("VB", "VBG")), None)
    if verb is None:
        return False
    base = lex.verb_base(verb) or verb
    if lex.verb_meaning(base) != "touch":
        return False
    negations = set(lex.function_words("negation_particles"))
    if any(t.word in negations for t in vp.tokens):
        return True
    return parent is not None and parent.label == "SBAR" and any(t.word == "without" for t in parent.tokens)


def object_phrases(tree: Phrase, lex: Lexicon) -> list[Phrase]:
    """The noun phrases whose objects the answer must use (see the module docstring)."""
    out: list[Phrase] = []
    pronouns = set(lex.function_words("pronouns"))

    def introduced(np_: Phrase) -> bool:
        """An opening noun phrase that a later pronoun refers to ("the big barrel: go near it")."""
        return any(t.word in pronouns and t.index >= np_.span[1] for t in tree.leaves())

    def visit(p: Phrase, parent: Phrase | None, exempt: bool) -> None:
        for c in p.children:
            if c.label == "NP":
                conj = any(t.tag == "CC" for t in c.tokens) and any(k.label == "NP" for k in c.children)
                if not exempt and not (p.label == "S" and introduced(c)) and not conj:
                    out.append(c)
                # inside an NP: landmarks and exceptions (the outer phrase is checked), conjuncts are checked
                visit(c, p, exempt or not conj)
            elif c.label == "VP":
                visit(c, p, exempt or _touch_negated(c, p, lex))
            else:
                visit(c, p, exempt)

    visit(tree, None, False)
    return out


def _distances(words: list[str], lex: Lexicon) -> list[tuple[str, float]]:
    units = lex.wording().units
    out = []
    for k, w in enumerate(words):
        if is_number(w) and k + 1 < len(words) and words[k + 1] in units:
            out.append((f"{w} {words[k + 1]}", round(float(w) * units[words[k + 1]], 3)))
    return out


def _check_distances(words: list[str], explicit, lex: Lexicon) -> None:
    for text, metres in _distances(words, lex):
        # "about D" is the band D +- ABOUT_M (SPEC 8.1): its bounds carry the distance
        if not any(c.distance is not None and abs(c.distance - metres) <= ABOUT_M + 1e-6 for c in explicit):
            raise DroppedPhraseError(text, "keep as a distance in")


def check_nothing_dropped(grounding, lex: Lexicon) -> None:
    """Raise DroppedPhraseError naming the first object phrase or distance the answer leaves out."""
    tree = grounding.parse
    explicit = [c for s in grounding.alternative_sets for c in s if not c.is_implicit_collision]
    if tree is None:
        # an answer read clause by clause (SPEC 9.8's manipulation) has no one parse: its words
        # still must not lose a distance ("put the cup near the can, 0.1 m from it" lost it)
        _check_distances(grounding.instruction.split(), explicit, lex)
        return
    used = {c.child for c in explicit}
    grounded: dict[tuple[int, int], set[str]] = {}
    for pg in grounding.phrases:
        if pg.label == "NP":
            grounded.setdefault(tuple(pg.span), set()).update(
                s.name for s, _ in pg.symbols if getattr(s, "kind", "object") == "object")
    for np_ in object_phrases(tree, lex):
        objects = grounded.get(np_.span)
        if objects and not objects & used:
            raise DroppedPhraseError(np_.text())
    _check_distances([t.word for t in tree.leaves()], explicit, lex)


# "on the counter" as where the BASE goes: the robot cannot stand on an object, and the DCG reads it
# as "near the counter" ("the yellow block on the counter" for a block on the floor went near both)
_ON_OBJECT = re.compile(r"^on(?:to)? (?:(?:the|a|an|this|that) )?(?!(?:the|a|an|this|that|your|my|its|left|right|"
                        r"way|other|far|near|opposite|top|side|back|front)\b)")  # "on blue brick": terse, no article


class PlaceOnObjectError(InstructionError):
    """A place 'on X' for the robot itself: it puts things on objects, it never stands on one."""

    kind = "cannot-do"

    def __init__(self, phrase: str):
        self.phrase = phrase
        super().__init__(f"'{phrase}' is a place on an object, where the robot itself cannot go: to put "
                         f"something there say \"put the ... {phrase}\", to go there say \"go to\" or "
                         f"\"go next to\" it")


def check_no_place_on_an_object(grounding) -> None:
    """Raise PlaceOnObjectError for a place phrase 'on X' of the verb (not inside a noun phrase,
    where "the cup on the table" describes the cup) grounded as a region of an object."""
    nps = [pg.span for pg in grounding.phrases if pg.label == "NP"]
    for pg in grounding.phrases:
        if pg.label != "PP" or not _ON_OBJECT.match(pg.text.lower()):
            continue
        if any(a <= pg.span[0] and pg.span[1] <= b and (a, b) != tuple(pg.span) for a, b in nps):
            continue
        explicit = [c for c in grounding.constraint_set if not c.is_implicit_collision]
        for s, _ in pg.symbols:
            obj = getattr(s, "child", None) if getattr(s, "kind", None) != "object" else None
            by_base = [c for c in explicit if c.child == obj and c.parent == "base"]
            by_part = [c for c in explicit if c.child == obj and c.parent != "base"]  # "put your hand on X"
            if obj is not None and by_base and not by_part:
                raise PlaceOnObjectError(pg.text)


class MixedWindowsError(InstructionError):
    """'stay to the left of X' read as near X all along the path AND the side at the end: a
    reading of neither wording, refused naming the phrase."""

    kind = "unclear"

    def __init__(self, phrase: str, obj: str, side: str = "left"):
        self.phrase = phrase
        place = {"front": "in front of", "back": "behind"}.get(side, f"to the {side} of")
        name = obj.replace("_", " ")
        super().__init__(f"'{phrase}' is unclear: say \"go {place} the {name}\" (where to end) or "
                         f"\"stay near the {name}\" (all along the way)")


def check_one_window_per_place(grounding) -> None:
    """One verb phrase 'stay / keep + a side of X' grounded to a side of X at the end together
    with near X all along the path (first sight of the round-3 spanish probe: "stay at the left
    of the red box") is refused; "go behind X while staying near it" (two verb phrases) stands."""
    for pg in grounding.phrases:
        if pg.label != "VP" or pg.text.split(" ", 1)[0].lower() not in ("stay", "keep", "remain"):
            continue
        cs = [s for s, _ in pg.symbols if getattr(s, "relation", None)]
        for c in cs:
            if c.relation == "side" and c.window == "terminal" and any(
                    d.relation == "proximity" and d.child == c.child and d.window == "path" for d in cs):
                raise MixedWindowsError(pg.text, c.child, c.side or "left")


class TwoDestinationsError(InstructionError):
    """'go to X to Y': two destinations of one motion, read as near both at once."""

    kind = "unclear"

    def __init__(self, first: str, second: str):
        self.phrase = f"{first} {second}"
        super().__init__(f"'{first} {second}' gives one motion two destinations: say \"go {first}, then "
                         f"{second}\" for both in turn, or \"bring ... {second}\" / \"put ... on ...\" to "
                         f"carry something there")


_TO = ("to",), ("toward",), ("towards",), ("into",), ("onto",)
# prepositions of a way, a part or a start, not of a place where the motion ends ("with your base to X",
# "from the start to X", "via X to Y")
_NOT_A_PLACE = frozenset({"with", "without", "via", "through", "thru", "past", "from", "around", "round", "for",
                          "along", "across", "by", "passing", "off", "out", "using", "while"})


def check_one_destination(grounding) -> None:
    """A verb phrase with two bare 'to' places ("red box to the shelf", read as "go to the red box
    to the shelf") was near both at the end, at exit 0, where the person meant to carry the box
    there (fresh probe chef-02): refused, saying how to say either meaning."""
    tree = grounding.parse
    if tree is None:
        return

    def visit(p: Phrase) -> None:
        pps = [c for c in p.children if c.label == "PP" and (c.words in _TO or c.words[:1] and c.words[0] not in _NOT_A_PLACE)]
        tos = [c for c in pps if c.words in _TO]
        # "go to X to Y", and a place then a bare "to" ("behind! yellow block to the shelf" read as
        # "go behind the yellow block to the shelf": behind the block and near the shelf at once)
        if p.label == "VP" and tos and len(pps) >= 2:
            first = next(c for c in pps if c is not tos[-1])
            raise TwoDestinationsError(first.text(), tos[-1].text())
        for c in p.children:
            visit(c)

    visit(tree)


# Hedges that say something holds along the way (lexicon front_end.hedges). Skipping one is safe
# only when the answer has something that holds along the way; else the words it qualified were
# read at the end ("steer clear of the chair on the way" went away from the chair at the end).
PATH_HEDGES = ("on the way", "on your way", "on the way there", "along the way", "the whole way",
               "the entire way", "the whole time")


class PathHedgeError(InstructionError):
    """'on the way' skipped while nothing of the answer holds along the way."""

    kind = "unclear"

    def __init__(self, hedge: str):
        self.phrase = hedge
        super().__init__(f"'{hedge}' says something holds along the way, but no part of the instruction was "
                         f"read that way: say \"keep away from X\" or \"stay near X\" for all along the way, "
                         f"or leave out '{hedge}'")


def check_path_hedges(grounding, ignored: list[str], lex: Lexicon) -> None:
    """Raise PathHedgeError when a path hedge was skipped and the answer holds nothing along the way
    (an explicit path or once constraint, or a negated touch, whose meaning is an implicit one)."""
    hedge = next((h for h in ignored if h.lower() in PATH_HEDGES), None)
    if hedge is None or grounding.parse is None:
        return
    sets = grounding.alternative_sets or [grounding.constraint_set]
    if any(c.window in ("path", "once") for s in sets for c in s if not c.is_implicit_collision):
        return

    def negated_touch(p: Phrase, parent: Phrase | None) -> bool:
        return (p.label == "VP" and _touch_negated(p, parent, lex)) or any(negated_touch(c, p) for c in p.children)

    if not negated_touch(grounding.parse, None):
        raise PathHedgeError(hedge)
