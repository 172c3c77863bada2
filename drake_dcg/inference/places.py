"""SPEC 9.1-9.3 readings around the DCG: sides in their frames, the start, between, past, via.

Sides (9.1). The DCG grounds a side phrase ("behind X", "to the left of X") to section 4's
half-plane variable of X, which says which face the phrase names (half_plane_x active: front,
inverted: back; half_plane_y active: left, inverted: right); its factors, corpora and training
are unchanged by this. `with_sides` turns each such constraint into 9.1's `side` with the frame
9.1's rules give: explicit wording settles it ("X's left", "its own left" -> object; "as you
see it", "from here", "from where you are", "from your side" -> viewer); else front / back of a
fronted type (lexicon `fronted: true`: chair, couch, sink, fridge) is the object's, of any other
type the viewer's; left / right of a fronted object is the object's when the robot starts in
its back wedge (both readings agree), and otherwise both readings fit: exit 2 naming both
(questions, SPEC 9.7, come later).

Clauses (9.2, 9.3). An instruction is cut at its stage markers (", then", "and then", ". ");
clauses about the start ("come back here", "go back to where you started", "stay where you
are"), between ("stop between X and Y", "drive between X and Y to Z", "go through the gap
between X and Y"), past ("go past X", "pass left of X", "go by X on the right") and via ("go
to Z via X") are read here, their objects found by the model itself (each noun phrase grounded
as "go to NP"); the other clauses are grounded by the DCG as before, and the stages joined in
order. An instruction with none of these is exactly what the DCG answers.
"""
from __future__ import annotations

import re
import time
from dataclasses import dataclass, field, replace

import numpy as np

from drake_dcg.inference.errors import AmbiguousReferenceError, GroundingError, NoReferentError
from drake_dcg.inference.result import Grounding
from drake_dcg.symbols import (MAX_STAGES, START, Constraint, find_conflicts, stages_of,
                               with_implicit_constraints)
from drake_dcg.world import WorldModel

# SPEC 9.1: types whose own front people mean (a lexicon type may add itself with `fronted: true`).
FRONTED_TYPES = ("chair", "couch", "sink", "fridge")
HALF_PLANE_SIDE = {("half_plane_x", "active"): "front", ("half_plane_x", "inverted"): "back",
                   ("half_plane_y", "active"): "left", ("half_plane_y", "inverted"): "right"}
STAY_RADIUS_M = 0.3     # SPEC 9.2: "stay here" keeps the base within 0.3 m of the start
PAST_RADIUS_M = 1.0     # SPEC 9.3: "go past X" without a side comes within 1.0 m of X once


SIDE_HALF_PLANE = {side: pair for pair, side in HALF_PLANE_SIDE.items()}


def as_dcg_labels(constraints: list[dict]) -> list[dict]:
    """A case's constraints as the DCG grounds them: each base `side` (either frame) back to the
    half-plane variable `with_sides` turns into it, so plain cases labelled by SPEC 9.1 train the
    same factors (the frame comes from 9.1's rules and the words, not from the factors)."""
    out = []
    for c in constraints:
        if isinstance(c, dict) and c.get("relation") == "side" and c.get("parent") == "base" \
                and c.get("side") in SIDE_HALF_PLANE:
            relation, expression = SIDE_HALF_PLANE[c["side"]]
            c = {k: v for k, v in c.items() if k not in ("side", "frame")}
            c.update(relation=relation, expression=expression)
        out.append(c)
    return out


class AmbiguousSideError(GroundingError):
    """SPEC 9.1: the left / right of a fronted object the robot does not face from behind has two
    readings (its own, or as the robot sees it); both are named."""

    def __init__(self, phrase: str, child: str, side: str, options=()):
        other = {"left": "right", "right": "left"}[side]
        self.child, self.side = child, side
        self.options = tuple(tuple(o) for o in options)  # the set of each reading: own frame, then viewer
        super().__init__(
            f"'{phrase}' has two readings: {child}'s own {side}, which is your {other} as you face it, "
            f"or your {side} as you look at it; say \"{child.replace('_', ' ')}'s own {side}\" or "
            f"\"the {side} of the {child.replace('_', ' ')} as you see it\"", phrase)
        self.readings = ("object", "viewer")


class PairCountError(GroundingError):
    """SPEC 9.3: "between the two cones" names exactly two objects."""


# -- frames (9.1) ------------------------------------------------------------------------------

_VIEWER_WORDS = re.compile(r",?\s*\b(as you see (?:it|them)|as seen from here|from where you are(?: now)?|"
                           r"from here|from your side)\b")
_OWN = re.compile(r"\b(its|their) own (left|right|front|back)(?: side)?\b")
_POSSESSIVE = re.compile(r"\b(the (?:[a-z]+ ){0,3}?[a-z]+) ?'s (?:own )?(left|right|front|back)(?: side)?\b")
# SPEC 9.1 names the viewer frame's back "the far side": "the far / other / opposite side of X" is
# behind X as the robot sees it from the start, "the near side of X" in front of it (any type,
# fronted or not: "far" and "near" are said from where the robot is).
_FAR_WORDS = ("far", "other", "opposite")
_FAR_NEAR = re.compile(r"\b(?:(?:over |round |around )?to |at |on |by )?the (far|other|opposite|near) "
                       r"(?:side|end) of\b")
_SIDE_PHRASE = {"left": "the left of", "right": "the right of", "front": "the front of", "back": "the back of"}


def _as_of(side: str, np_text: str) -> str:
    """'the left of X' / 'in front of X' / 'behind X' for a side word and its noun phrase."""
    if side == "front":
        return f"in front of {np_text}"
    if side == "back":
        return f"behind {np_text}"
    return f"the {side} of {np_text}"


def frame_hint(text: str) -> tuple[str | None, str]:
    """(the frame explicit wording asks for, the text said the way the grammar reads it)."""
    hint = None
    if _VIEWER_WORDS.search(text) and not re.search(r"\b(move|stay)\b[^,]*\bfrom here\b", text):
        hint = "viewer"
        text = _VIEWER_WORDS.sub("", text)
    if _FAR_NEAR.search(text):  # "the far side of X" is SPEC 9.1's viewer back, "the near side" its front
        hint = "viewer"
        text = _FAR_NEAR.sub(lambda m: "to behind" if m.group(1) in _FAR_WORDS else "to in front of", text)

    def own(m):
        return _as_of(m.group(2), "it")

    def poss(m):
        return _as_of(m.group(2), m.group(1))

    t2 = _POSSESSIVE.sub(poss, _OWN.sub(own, text))
    if t2 != text:
        hint, text = "object", t2
    text = re.sub(r"\bto (in front of|behind)\b", r"\1", text)  # "go to in front of X" -> "go in front of X"
    return hint, re.sub(r"\s+", " ", text).strip()


def fronted(world: WorldModel, name: str, lexicon=None) -> bool:
    o = world.object(name)
    if lexicon is not None:
        entry = (lexicon.raw.get("types") or {}).get(o.type) or {}
        if "fronted" in entry:
            return bool(entry["fronted"])
    return o.type in FRONTED_TYPES


def side_of(c: Constraint, world: WorldModel, hint: str | None, lexicon=None, phrase: str = "",
            ambiguous: str | None = None) -> Constraint:
    """A half-plane constraint of the DCG as SPEC 9.1's side (other constraints unchanged)."""
    which = HALF_PLANE_SIDE.get((c.relation, c.expression))
    if which is None:
        return c
    if hint is not None:
        frame = hint
    elif not fronted(world, c.child, lexicon):
        frame = "viewer"
    elif which in ("front", "back"):
        frame = "object"
    else:
        from drake_dcg.place_regions import point_margins

        back = Constraint("side", "base", c.child, side="back", frame="object")
        if float(point_margins(world, back, world.start_xy[None])[0]) > 0:
            frame = "object"  # the robot faces X's back: its own left is the robot's left
        elif ambiguous is not None:
            frame = ambiguous  # one reading of a question's options
        else:
            raise AmbiguousSideError(phrase or f"the {which} of {c.child}", c.child, which)
    return Constraint("side", c.parent, c.child, c.window, "active", None, c.stage, side=which, frame=frame)


def with_sides(g: Grounding, world: WorldModel, hint: str | None, lexicon=None,
               ambiguous: str | None = None) -> Grounding:
    """The grounding with its half-plane constraints (and its alternatives') as sides."""
    def conv(pairs):
        out = {}
        for c, p in pairs:
            out[side_of(c, world, hint, lexicon, g.instruction, ambiguous)] = p
        return tuple(out.items())

    if not any(c.relation in ("half_plane_x", "half_plane_y") for s in (g.constraints, *g.alternatives)
               for c, _ in s):
        return g
    _refuse_negated_sides(g)
    cs = conv(g.constraints)
    alts = tuple(conv(a) for a in g.alternatives)

    def phrase(pg):  # the phrases' own symbols in the same words (an ambiguous one keeps the DCG's)
        try:
            return replace(pg, symbols=tuple((side_of(x, world, hint, lexicon, "", ambiguous)
                                              if isinstance(x, Constraint) else x, p)
                                             for x, p in pg.symbols))
        except AmbiguousSideError:
            return pg

    return replace(g, constraints=cs, alternatives=alts, phrases=tuple(phrase(pg) for pg in g.phrases),
                   conflicts=tuple(tuple(x) for x in find_conflicts(c for c, _ in cs)))


_NEGATION = re.compile(r"^(?:do n't|don't|do not|never|not)\b")


def _refuse_negated_sides(g: Grounding) -> None:
    """A side phrase inside a negation ("don't go behind X", "without going behind X") is refused:
    the DCG reads it as the side itself, which would exit 0 with the opposite goal."""
    text = " " + g.instruction.lower().replace("n't", " n't") + " "
    for pg in g.phrases:
        if pg.label != "VP" or not any(isinstance(x, Constraint) and x.relation.startswith("half_plane")
                                       for x, _ in pg.symbols):
            continue
        vp = pg.text.lower()
        if _NEGATION.match(vp) or f"without {vp}" in text:
            raise GroundingError(f"'{pg.text}' asks to keep off a side of an object, which is not supported: "
                                 f"say where to go instead (e.g. \"go in front of X\")", pg.text)


# -- clauses (9.2, 9.3) ------------------------------------------------------------------------

_STAGE_MARK = re.compile(r"\s*(?:,\s*(?:and\s+)?then|\band then\b|\bthen\b|\.(?=\s|$)|;)\s*")
_START_GOAL = re.compile(
    r"^(?:please )?(?:(?:come|go|get|head|drive) back(?: here| to (?:the start|your start|the starting point|"
    r"your starting point|where you (?:started|were|began)|the start position))?|"
    r"return(?: here| to (?:the start|your start|the starting point|your starting point|where you "
    r"(?:started|were|began)))?|(?:go |get )?back (?:to )?where you (?:were|started)|"
    r"go to (?:the start|your starting point|the starting point|where you started))(?: please)?$")
_STAY = re.compile(r"^(?:please )?(?:stay (?:here|put|where you are)|(?:do not|don't|dont) move(?: from here)?|"
                   r"remain where you are)(?:\s*(?:,|and)\s*(?P<rest>.+))?$")
_VERB_BETWEEN = r"(?:go|get|stand|stop|wait|park|drive|pass|move|head)"
_BETWEEN = re.compile(
    rf"^(?:please )?(?P<verb>{_VERB_BETWEEN})(?: (?:right|straight))?(?P<through> through)?(?: the gap)? between "
    r"(?P<pair>.+?)(?: (?:to|and go to|then go to|on to|onto|toward|towards) (?P<dest>.+))?$")
_PAST = re.compile(
    r"^(?:please )?(?P<verb>(?:go|drive|move|head) (?:past|by)|pass(?: by)?|swing by)"
    r"(?: (?:on )?(?:the )?(?P<side1>left|right)(?: side)? of)? (?!way of)(?P<np>.+?)"
    r"(?: on (?:the |your )?(?P<side2>left|right)(?: side)?)?"
    r"(?: (?:to|and go to|on to|toward|towards) (?P<dest>.+))?$")
_VIA = re.compile(r"^(?P<main>.+?),? (?:via|by way of|passing(?: by)?) (?P<np>.+?)$")


@dataclass
class _Stage:
    constraints: list = field(default_factory=list)   # (Constraint, probability)


def _clauses(text: str) -> list[str]:
    return [c.strip(" ,") for c in _STAGE_MARK.split(text) if c and c.strip(" ,")]


def _kind(clause: str) -> str | None:
    if _START_GOAL.match(clause):
        return "start"
    if _VIA.match(clause):
        return "via"
    if _STAY.match(clause):
        return "stay"
    if _BETWEEN.match(clause):
        return "between"
    m = _PAST.match(clause)
    if m and (m.group("side1") or m.group("side2") or not m.group("verb").endswith(" by")):
        return "past"  # SPEC 9.3; "go by X" alone keeps section 5's "next to X"
    return None


class _Reader:
    """Grounds the DCG's clauses and finds the objects of this module's noun phrases."""

    def __init__(self, model, world: WorldModel, ground_dcg, hint, lexicon, ambiguous=None):
        self.model, self.world, self.ground_dcg, self.hint, self.lex = model, world, ground_dcg, hint, lexicon
        self.ambiguous = ambiguous
        self.groundings: list[Grounding] = []

    def stages(self, text: str) -> list[_Stage]:
        g = with_sides(self.ground_dcg(self.model, text, self.world), self.world, self.hint, self.lex, self.ambiguous)
        self.groundings.append(g)
        explicit = [(c, p) for c, p in g.constraints if not c.is_implicit_collision]
        K = stages_of(c for c, _ in explicit)
        out = [_Stage() for _ in range(K)]
        for c, p in explicit:
            out[(c.stage or 1) - 1].constraints.append((c.with_stage(None), p))
        return out

    def one(self, np_text: str) -> str:
        """The object a singular noun phrase names, as the model reads "go to NP"."""
        g = self.ground_dcg(self.model, f"go to {np_text}", self.world)
        names = list(dict.fromkeys(c.child for c, _ in g.constraints if c.relation == "proximity"
                                   and c.expression == "active" and c.child != START))
        if len(names) != 1:
            raise NoReferentError(f"'{np_text}' names no one object", np_text)
        more = [c for c, _ in g.constraints if not c.is_implicit_collision
                and not (c.relation == "proximity" and c.child == names[0] and c.expression == "active")]
        if more:  # "between X and Y and face Z": the words after the pair would be dropped (SPEC 9.6)
            raise GroundingError(f"'{np_text}' is more than the object it names: I did not understand what to do "
                                 f"with the words after it; say them as a stage of their own (e.g. \"..., then "
                                 f"face the chair\")", np_text)
        return names[0]

    def pair(self, text: str) -> tuple[str, str]:
        """The two objects of "between ...": "X and Y", or a plural ("the two cones", "both cones")."""
        text = text.strip()
        if " and " in text:
            a, b = text.split(" and ", 1)
            x, y = self.one(a), self.one(b if b.startswith(("the ", "a ", "an ", "it")) else b)
            if x == y:
                raise GroundingError(f"'{text}' names {x} twice: between needs two objects", text)
            return x, y
        words = [w for w in re.split(r"\s+", text) if w]
        plural = next((w for w in words if w in self.lex.plurals()), None)
        if plural is None:
            raise GroundingError(f"'between {text}' needs two objects: say 'between X and Y' or "
                                 f"'between the two cones'", text)
        otype = self.lex.type_of_noun(plural)
        colours = [w for w in words if w in self.lex.colors]
        names = [o.name for o in self.world.objects if (otype == "*" or o.type == otype)
                 and all(o.color == c for c in colours)]
        if len(names) != 2:
            raise PairCountError(f"'{text}' names {len(names)} object{'s' * (len(names) != 1)}"
                                 f"{' (' + ', '.join(names) + ')' if names else ''}, not the two 'between' needs",
                                 text)
        return names[0], names[1]


def ground_places(model, instruction: str, world: WorldModel, ground_dcg, lexicon) -> Grounding:
    """SPEC 9.1-9.3 readings of `instruction` (module docstring); `ground_dcg(model, text, world)`
    grounds what this module does not read. Both frames of a fronted object's left / right fit:
    AmbiguousSideError with the set of each reading (`options`)."""
    from drake_dcg.inference.choices import current

    try:  # SPEC 9.7: an answered question fixes the frame (None: both readings raise)
        return _ground_places(model, instruction, world, ground_dcg, lexicon, current().frame)
    except AmbiguousSideError as e:
        options = [tuple(c for c, _ in _ground_places(model, instruction, world, ground_dcg, lexicon, frame)
                         .constraints) for frame in ("object", "viewer")]
        raise AmbiguousSideError(e.phrase, e.child, e.side, options) from None


def _ground_places(model, instruction: str, world: WorldModel, ground_dcg, lexicon,
                   ambiguous: str | None = None) -> Grounding:
    t0 = time.perf_counter()
    text = re.sub(r"\s+", " ", instruction.strip().lower())
    hint, text = frame_hint(text)
    clauses = _clauses(text)
    kinds = [_kind(c) for c in clauses]
    reader = _Reader(model, world, ground_dcg, hint, lexicon, ambiguous)
    if not any(kinds):
        g = ground_dcg(model, text if hint else instruction, world)
        g = with_sides(g, world, hint, lexicon, ambiguous)
        return replace(g, instruction=instruction) if hint else g
    stages: list[_Stage] = []
    run: list[str] = []

    def flush():
        if run:
            stages.extend(reader.stages(", then ".join(run)))
            run.clear()

    for clause, kind in zip(clauses, kinds):
        if kind is None:
            run.append(clause)
            continue
        flush()
        stages.extend(_read_clause(reader, clause, kind))
    flush()
    if len(stages) > MAX_STAGES:
        from drake_dcg.language.structure import TooManyStagesError

        raise TooManyStagesError(len(stages), MAX_STAGES)
    staged = len(stages) > 1
    probs: dict[Constraint, float] = {}
    for k, st in enumerate(stages, 1):
        for c, p in st.constraints:
            c = c.with_stage(k) if staged else c
            probs[c] = max(p, probs.get(c, 0.0))
    full = with_implicit_constraints(list(probs), world.names)
    cs = tuple((c, probs.get(c, 1.0)) for c in full)
    first = reader.groundings[0] if reader.groundings else None
    return Grounding(instruction, cs, tuple(p for g in reader.groundings for p in g.phrases),
                     first.parse if first else None, sum(g.parse_ms or 0.0 for g in reader.groundings),
                     (time.perf_counter() - t0) * 1e3 - sum(g.parse_ms or 0.0 for g in reader.groundings),
                     tuple(tuple(x) for x in find_conflicts(full)),
                     sum(g.log_probability for g in reader.groundings), getattr(model, "kind", "dcg"),
                     1, (), extra={"places": [k or "dcg" for k in kinds], "stages": len(stages)})


def _pair_and_rest(text: str, lexicon) -> tuple[str, str]:
    """"the table and the counter and face the counter" -> ("the table and the counter", "face the
    counter"): an "and" before a verb ends the pair of "between" (nothing after it is dropped)."""
    words = text.split(" ")
    for k, w in enumerate(words):
        if w == "and" and k > 0 and k + 1 < len(words) and "VB" in lexicon.tags(words[k + 1]):
            return " ".join(words[:k]), " ".join(words[k + 1:])
    return text, ""


def _read_clause(reader: _Reader, clause: str, kind: str) -> list[_Stage]:
    """The stages of one clause this module reads (one, or the destination's stages with the
    once constraint in the first of them)."""
    if kind == "start":
        return [_Stage([(Constraint("proximity", "base", START), 1.0)])]
    if kind == "stay":
        stay = (Constraint("proximity", "base", START, "path", "active", STAY_RADIUS_M), 1.0)
        rest = _STAY.match(clause).group("rest")
        if not rest:
            return [_Stage([stay])]
        stages = reader.stages(rest)
        for st in stages:  # the robot stays put through every stage of what follows
            st.constraints.insert(0, stay)
        return stages
    if kind == "between":
        m = _BETWEEN.match(clause)
        pair, rest = _pair_and_rest(m.group("pair"), reader.lex)
        if rest:  # "go between X and Y and face Y": the verb phrase after the pair joins its stage (SPEC 9.6)
            stages = _read_clause(reader, clause[:m.start("pair")] + pair, kind)
            more = reader.stages(rest)
            stages[-1].constraints.extend(more[0].constraints)
            return stages + more[1:]
        x, y = reader.pair(pair)
        dest = m.group("dest")
        passing = dest or m.group("through") or m.group("verb") in ("drive", "pass")
        c = Constraint("between", "base", x, "once" if passing else "terminal", child2=y)
        if not dest:
            return [_Stage([(c, 1.0)])]
        stages = reader.stages(f"go to {dest}")
        stages[0].constraints.insert(0, (c, 1.0))
        return stages
    if kind == "past":
        m = _PAST.match(clause)
        np_text = m.group("np").strip()
        which = m.group("side1") or m.group("side2")
        x = reader.one(np_text)
        c = (Constraint("side", "base", x, "once", side=which, frame="viewer") if which
             else Constraint("proximity", "base", x, "once", distance=PAST_RADIUS_M))
        dest = m.group("dest")
        if not dest:
            return [_Stage([(c, 1.0)])]
        stages = reader.stages(f"go to {dest}")
        stages[0].constraints.insert(0, (c, 1.0))
        return stages
    m = _VIA.match(clause)
    x = reader.one(m.group("np"))
    stages = reader.stages(m.group("main"))
    stages[-1].constraints.insert(0, (Constraint("proximity", "base", x, "once"), 1.0))
    return stages


def relabel_expected(sets, world: WorldModel, instruction: str, lexicon=None):
    """SPEC 9.1's relabelling of expected sets that hold half-planes (a generated corpus, a case
    file of schema 2): (the sets with sides, ()) or, when both frames fit a fronted object's
    left / right, (None, the two readings' sets). Sets without half-planes come back as they are."""
    if not any(c.relation in ("half_plane_x", "half_plane_y") for s in sets for c in s):
        return sets, ()
    hint = frame_hint(instruction.lower())[0]
    try:
        return frozenset(frozenset(side_of(c, world, hint, lexicon) for c in s) for s in sets), ()
    except AmbiguousSideError:
        if len(sets) != 1:
            return sets, ()
        (s,) = tuple(sets)
        return None, tuple(tuple(side_of(c, world, hint, lexicon, "", f) for c in s) for f in ("object", "viewer"))
