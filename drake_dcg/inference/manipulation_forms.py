"""Terse manipulation wording read as its full form before SPEC 9.8's reading (manipulation_language).

Gamers and people on a phone type manipulation requests the way they type motion ones, and
SPEC 8.4's "a missing article changes nothing" and 8.2's "the verb carries over" hold for them
too. `manipulation_wording(text, lex, world)` spells out, for the clauses headed by a
manipulation verb only (a motion clause is left as typed):

- missing articles: "get red cup", "put blue block on yellow block", "move red cup to counter",
  "put cup on floor" -> "the" before each object phrase after the verb and after a place word;
- run-on requests whose commas the normaliser dropped: a manipulation verb right after an
  object's noun starts the next clause ("get cup put on counter" -> "get cup and put on counter",
  SPEC 9.8: manipulation verbs joined by "and" are stages in order);
- a put with its object left out after a pick-up: "get cup, put on counter" -> "put it on the
  counter" ("it" after a pick-up is the held object, 9.8);
- the verb gapped in a later stage: "put the cup on the shelf then the can on the table" -> "...
  then put the can on the table" (8.2);
- "put / leave X over Y" (Spanish "sobre") is "on Y": the robot only places on surfaces;
- serial verbs: "go get the hammer" is "get the hammer" (SPEC 8.4: "go and touch X" is one verb
  phrase);
- "on S next to Y" (a second place after a surface) is asked, SPEC 9.7: on the S that is next to
  Y, or next to Y where Y stands on S (the on() unwritten, 9.8); an answer (inference.choices)
  picks the reading, "right" before the second place only stresses it ("right by the cup");
- "leave it / that" + a place after a pick-up is a put ("take X and leave it next to Y": the
  held object cannot be "gone away from", SPEC 5's other meaning of leave).

The result is only used when SPEC 9.8's reader takes it as a manipulation request; otherwise
the text goes on as typed (drake_dcg.inference.alternatives).
"""
from __future__ import annotations

import re
from dataclasses import replace

from drake_dcg.inference.errors import AmbiguousAttachmentError
from drake_dcg.inference.manipulation_language import ManipulationError, ground_manipulation
from drake_dcg.language.errors import UnknownWordError
from drake_dcg.language.normalize import is_goal_free
from drake_dcg.lexicon import Lexicon
from drake_dcg.symbols import FLOOR
from drake_dcg.world import WorldModel

PICK = ("pick", "grab", "take", "lift", "get", "fetch", "grasp", "hold", "grip", "snatch")
PUT = ("put", "place", "set", "drop", "stack", "stick", "pop", "lay", "keep", "pose", "chuck")  # the last three:
# put verbs of other Englishes (manipulation_language.PUT_ALIASES), a put only before an object that can be held
BRING = ("bring", "carry", "move", "transport", "deliver")
VERBS = frozenset(PICK + PUT + BRING)
PARTICLES = frozenset({"up", "down"})
# words after which an object phrase follows in a manipulation clause
PLACE_WORDS = frozenset({"on", "onto", "to", "near", "by", "beside", "behind", "of", "between", "off", "from",
                         "toward", "towards"})
SIDE_WORDS = frozenset({"left", "right", "front", "back", "top", "side", "middle", "edge", "end", "next", "one"})
SURFACES = frozenset({"floor", "ground"})
PLACE_START = frozenset({"on", "onto", "next", "near", "by", "beside", "behind", "between", "in", "into",
                         "left", "right", "close", "to"})
MARKERS = frozenset({"then", "and", "finally", "next", "afterwards", "now", "but"})
PRONOUNS = frozenset({"it", "that"})
SERIAL = frozenset({"go", "come"})
# a second place after "on S" ("on table next to block"): S described, or a place of the verb
SECOND_PLACE = frozenset({"next", "near", "by", "beside", "behind", "left", "right", "front", "close"})
COURTESY = frozenset({"please", "pls", "plz", "thanks", "thx", "ty", "cheers", "ta"})
# courtesy before a clause's verb ("please take red cup", "kindly put blue block on shelf")
LEADING_COURTESY = frozenset({"please", "pls", "plz", "kindly", "just"})
# words before a second place's side word ("to the left of the tin", "in front of it")
LEAD_INS = frozenset({"to", "the", "in", "on"})
# places "right" stresses in a second place ("on the table right by the cup", "right next to it")
INTENSIFIED = frozenset({"by", "next", "beside", "behind", "near", "in", "against", "up"})
_NOUN_TAGS = frozenset({"NN", "NNS", "JJ", "JJR", "JJS"})


def manipulation_reading(model, instruction: str, world: WorldModel, placed, lex: Lexicon):
    """SPEC 9.8's reading of `instruction` (manipulation_language.ground_manipulation); where the
    words as typed give none, or are refused, the reading with the left-out words spelled out.
    None when neither is a manipulation request (the text then goes on as typed). "the thing on
    the table" picks among the objects resting on the table (inference.resting_on)."""
    from drake_dcg.inference.resting_on import resting_on_grounder

    avoided = _avoiding(model, instruction, world, placed, lex)
    if avoided is not None:
        return avoided
    described = _take_described(model, instruction, world, placed, lex)
    if described is not None:
        return described
    placed = resting_on_grounder(placed)
    try:
        g = ground_manipulation(model, instruction, world, placed, lex)
        typed_error = None
    except ValueError as e:
        g, typed_error = None, e
    verb_read: list = []  # the places an answer read as the verb's
    if g is not None:
        if g.question is None:
            # SPEC 9.7: "put it on the counter next to the tin" reads as on the counter that is next
            # to the tin, or next to the tin on its surface; where the sets differ that is a question
            # (AmbiguousAttachmentError); an answer "noun" keeps this grounding, "verb" reads the
            # place as the verb's (below, as the terse form is)
            clause: list[str] = []
            for w in re.sub(r"[^\w' ]", " ", instruction.lower()).split() + ["then"]:
                if w in MARKERS - {"next", "now"}:  # one clause at a time ("then place X next to it")
                    _second_place(clause, _Words(lex, world), verb_read)
                    clause = []
                else:
                    clause.append(w)
        if not verb_read:
            return g
        typed_error = None
    dropped: list[tuple[str, str, str]] = []  # (place, "on S", second place) read as the verb's
    try:
        text = manipulation_wording(instruction, lex, world, dropped)
        spelled = None if text == instruction else ground_manipulation(model, text, world, placed, lex)
    except ValueError as e:
        if isinstance(e, UnknownWordError) and typed_error is not None:
            raise  # "the wood table" in the spelled-out words: the front end reads name words
        if typed_error is not None and not isinstance(e, AmbiguousAttachmentError) and not (
                dropped and isinstance(e, _asking())):
            raise typed_error from None
        if isinstance(typed_error, UnknownWordError) and not isinstance(e, AmbiguousAttachmentError):
            raise typed_error from None  # "the wood table": the front end reads name words (a question
            # of where the place attaches is asked with them, inference.questions)
        raise
    if spelled is None:
        if typed_error is not None:
            raise typed_error
        return None
    for place, surface, second in dropped:
        _check_second_place(model, instruction, world, placed, lex, spelled, place, surface, second)
    said = set(instruction.split())
    check_terse(spelled, world, floor_meant=bool(said & SURFACES) and not set(text.split()) & SURFACES)
    return replace(spelled, instruction=instruction)


_AVOID_TAIL = re.compile(
    r"^(?P<core>.+?)(?: but| and)? (?P<avoid>(?:(?:do n't|do not|don't|never) (?:go|get|come) (?:too )?(?:near|close)(?: to)?|"
    r"while (?:avoiding|staying away from|keeping away from)|avoiding|avoid|(?:stay|keep|keeping|staying) away from))"
    r" (?P<np>(?:the|a|an|that|this) [a-z ]+|[a-z]+(?: [a-z]+)?)$")


def _avoiding(model, instruction: str, world: WorldModel, placed, lex: Lexicon):
    """ "put the block on the table but don't go near the chair", "get can avoid chair": a manipulation
    request with a trailing avoidance keeps the robot away from X along every stage's path (SPEC 8.4:
    negated places hold over "the stage's path, or the whole motion"); None when the words before
    it are no manipulation request."""
    from drake_dcg.symbols import find_conflicts, stages_of, with_implicit_constraints

    m = _AVOID_TAIL.match(instruction)
    if m is None:
        return None
    g = manipulation_reading(model, m.group("core"), world, placed, lex)
    if g is None or g.question is not None or len(g.alternative_sets) > 1:
        return None
    np_text = m.group("np") if words_start(m.group("np")) else f"the {m.group('np')}"
    a = placed(model, f"avoid {np_text}", world)
    away = [c for c, _ in a.constraints if not c.is_implicit_collision]
    if len(a.alternative_sets) > 1 or not away or any(
            (c.relation, c.parent, c.window, c.expression) != ("proximity", "base", "path", "inverted") for c in away):
        return None
    explicit = [c for c, _ in g.constraints if not c.is_implicit_collision]
    k = stages_of(explicit)
    added = [c.with_stage(s if k > 1 else None) for s in range(1, k + 1) for c in away]
    full = with_implicit_constraints(list(dict.fromkeys(explicit + added)), world.names)
    return replace(g, instruction=instruction, constraints=tuple((c, 1.0) for c in full),
                   phrases=g.phrases + tuple(p for p in a.phrases if p.label == "NP"),
                   conflicts=tuple(tuple(x) for x in find_conflicts(full)))


def words_start(np_text: str) -> bool:
    return np_text.split(" ", 1)[0] in ("the", "a", "an", "that", "this")


_TAKE_ON = re.compile(r"\b(?:take|grab|get|fetch|lift) (?=(?:the|a|an|that|this) [a-z ]+? (?:on top of|on) (?:the|a|an|that) )")


def _take_described(model, instruction: str, world: WorldModel, placed, lex: Lexicon):
    """ "take the thing on the table ...": "on the table" describes what to take when objects rest
    on the table (the pick-up of one of them, not putting it back where it is); else None."""
    from drake_dcg.inference.resting_on import resting_on_grounder

    text = _TAKE_ON.sub("pick up ", instruction)
    if text == instruction:
        return None
    tracker = resting_on_grounder(placed)
    try:
        g = ground_manipulation(model, text, world, tracker, lex)
    except ValueError:
        if tracker.used:
            raise
        return None
    return replace(g, instruction=instruction) if g is not None and tracker.used else None


class _Words:
    def __init__(self, lex: Lexicon, world: WorldModel):
        self.lex = lex
        self.names = {w for n in world.names for w in n.lower().split("_") if len(w) > 1}

    def starts_object(self, w: str | None) -> bool:
        """A word that begins an object phrase with no determiner ("red", "cup", "wood", "floor")."""
        if w is None or w in SIDE_WORDS or self.lex.robot_part(w) is not None:
            return False
        return w in SURFACES or w in self.names or bool(_NOUN_TAGS & set(self.lex.tags(w)))

    def ends_object(self, w: str) -> bool:
        return w in PRONOUNS or w in SURFACES or w in self.names or bool({"NN", "NNS"} & set(self.lex.tags(w)))

    def determiner(self, w: str | None) -> bool:
        return w is not None and "DT" in self.lex.tags(w)


def _verb_len(clause: list[str]) -> int:
    """Length of the clause's manipulation verb ("put", "pick up"), 0 when it has none."""
    if not clause or clause[0] not in VERBS:
        return 0
    return 2 if len(clause) > 1 and clause[1] in PARTICLES else 1


def _clauses(tokens: list[str], words: _Words) -> list[list[str]]:
    """Clauses, each starting with its marker ("then", "and") if any; a manipulation verb right
    after an object's noun starts a new clause (a comma the normaliser dropped)."""
    out: list[list[str]] = [[]]
    between = False
    for i, t in enumerate(tokens):
        prev = tokens[i - 1] if i else None
        if t == "between":
            between = True
        starts = (t in MARKERS and not (t == "and" and between) and not (t == "next" and i + 1 < len(tokens)
                                                                         and tokens[i + 1] == "to"))
        if starts and out[-1]:
            out.append([])
            between = False
        elif t in VERBS and prev is not None and words.ends_object(prev) and out[-1]:
            out.append(["and"])
            between = False
        out[-1].append(t)
    return [c for c in out if c]


def _body(clause: list[str]) -> tuple[list[str], list[str]]:
    """(markers, rest) of a clause; courtesy words before its verb are dropped (SPEC 8.4: they add
    nothing), so "please take red cup" gets its articles as "take red cup" does."""
    i = 0
    while i < len(clause) and clause[i] in MARKERS:
        i += 1
    j = i
    while j < len(clause) and clause[j] in LEADING_COURTESY:
        j += 1
    if j > i and j < len(clause) and (clause[j] in VERBS or clause[j] in SERIAL):
        return clause[:i], clause[j:]
    return clause[:i], clause[i:]


def manipulation_wording(text: str, lex: Lexicon, world: WorldModel, dropped: list | None = None,
                         keep_surface: str | None = None) -> str:
    """`text` with the manipulation clauses' left-out words spelled out (module docstring);
    `dropped`, `keep_surface`: as `_second_place`."""
    words = _Words(lex, world)
    clauses = _clauses(text.split(), words)
    out: list[str] = []
    last_verb: str | None = None  # the verb of the previous clause when it named a place, for gapping
    picked = False                # a pick-up came before: "it" is the held object
    for clause in clauses:
        marks, body = _body(clause)
        if body and body[0] in PUT + ("leave",):  # "put the cup over the table" (Spanish "sobre"): on it
            body = [("on" if w == "over" and k + 1 < len(body) and (words.determiner(body[k + 1])
                                                                    or words.starts_object(body[k + 1])) else w)
                    for k, w in enumerate(body)]
        if len(body) > 1 and body[0] in SERIAL and body[1] in VERBS:
            body = body[1:]  # "go get the hammer": serial verbs are one verb phrase (SPEC 8.4)
        if body and last_verb in PUT + BRING and (words.determiner(body[0]) or words.starts_object(body[0])) \
                and any(w in PLACE_START for w in body[1:]):
            body = [last_verb, *body]  # "..., then the can on the table": the verb carries over
        if picked and len(body) > 2 and body[0] == "leave" and body[1] in PRONOUNS and body[2] in PLACE_START:
            body = ["put", *body[1:]]
        n = _verb_len(body)
        if n and body[0] in PUT and len(body) > n and body[n] in PLACE_START - {"to"} and picked:
            body = [*body[:n], "it", *body[n:]]  # "get cup, put on counter": the held object
        if n and not (len(body) > n and (body[n] in PRONOUNS or words.determiner(body[n])
                                         or words.starts_object(body[n]))):
            n = 0  # no object after the verb ("get on the left side of X"): no manipulation clause
        if n:
            body = _second_place(_with_articles(body, n, words), words, dropped, keep_surface)
            last_verb = body[0] if any(w in PLACE_START for w in body[n:]) else None
            picked = picked or body[0] in PICK
        else:
            last_verb = None
        out.extend(marks + body)
    return " ".join(out)


def _with_articles(body: list[str], n: int, words: _Words) -> list[str]:
    """ "the" before each object phrase of a manipulation clause that has no determiner."""
    out = list(body[:n])
    for i in range(n, len(body)):
        w, prev = body[i], out[-1]
        if (i == n or prev in PLACE_WORDS or (prev == "and" and "between" in out)) and words.starts_object(w) \
                and not words.determiner(prev):
            out.append("the")
        out.append(w)
    return out


def _second_place(body: list[str], words: _Words, dropped: list | None = None, keep_surface: str | None = None
                  ) -> list[str]:
    """ "on the floor next to Y" is "next to Y" (the floor is no object a place can describe; that
    Y rests on the floor is checked after grounding, `check_terse`); "on S next to Y" with S an
    object has two readings (S described, or a second place of the verb), asked (SPEC 9.7,
    AmbiguousAttachmentError) unless an answer fixed one (inference.choices): "noun" keeps the
    words, "verb" drops "on S" (9.8: the on() the place implies is not written; `dropped` gets
    the place, checked after grounding by `_check_second_place`). `keep_surface`: for that place,
    drop the second place instead (the words "on S" alone, for that check)."""
    from drake_dcg.inference.choices import current

    for i, w in enumerate(body):
        # "bring X to S next to Y" is SPEC 9.8's bring rule's "on S" (S a surface): asked the same way
        to_surface = w == "to" and any(v in BRING + ("take",) for v in body[:i])
        if (w not in ("on", "onto") and not to_surface) or (i + 1 < len(body) and body[i + 1] == "top"):
            continue
        j = next((k for k in range(i + 1, len(body)) if body[k] in SECOND_PLACE), None)
        if j is None:
            return body
        if j + 1 < len(body) and body[j + 1] in ("of", "side", "hand"):  # "to the left of", "in front of"
            while j - 1 > i + 1 and body[j - 1] in LEAD_INS:
                j -= 1
        surface = body[i + 1:j]
        if surface[:1] in (["floor"], ["ground"]) or surface[:2] in (["the", "floor"], ["the", "ground"]):
            return body  # "on the floor 50 cm in front of Y": the floor's second place (manipulation_places)
        if not surface or not words.ends_object(surface[-1]):
            return body  # "on the left side of X": a side, not a surface
        if surface and surface[-1] in SURFACES and all(x in ("the", *SURFACES) for x in surface):
            return body[:i] + body[j:]
        end = len(body)  # the place, as typed, without a trailing "please" / "for me"
        while end > j + 1 and (body[end - 1] in COURTESY or is_goal_free(body[end - 1], words.lex)
                               or body[end - 2:end] == ["for", "me"]):
            end -= 2 if body[end - 2:end] == ["for", "me"] else 1
        place, on_s, second = " ".join(body[i:end]), " ".join(body[i:j]), " ".join(body[j:end])
        if body[j] == "right" and j + 1 < len(body) and body[j + 1] in INTENSIFIED:
            body = body[:j] + body[j + 1:]  # "on the table right by the cup": "right" only stresses "by"
        if keep_surface is not None and " ".join(re.sub(r"[^\w' ]", " ", place.lower()).split()) == \
                " ".join(re.sub(r"[^\w' ]", " ", keep_surface.lower()).split()):
            return body[:j] + body[end:]
        reading = current().attachment_for(place)
        if reading is None:
            raise AmbiguousAttachmentError(place, on_s, second)
        if reading == "verb":
            if dropped is not None:
                dropped.append((place, on_s, second))
            return body[:i] + body[j:]
        return body
    return body


def _asking() -> tuple[type, ...]:
    from drake_dcg.inference.questions import ASKING

    return ASKING


def _check_second_place(model, instruction: str, world: WorldModel, placed, lex: Lexicon, grounding, place: str,
                        surface: str, second: str) -> None:
    """The verb's reading of "on S next to Y" is next to Y with on(X, S) unwritten (SPEC 9.8), which
    holds only where Y rests on an object "S" can name; else the reading is refused naming both
    (a conflict known before planning: the question leaves it out and says why)."""
    text = manipulation_wording(instruction, lex, world, keep_surface=place)
    surfaces: set[str] | None = None
    try:
        g_s = ground_manipulation(model, text, world, placed, lex)
    except _asking() as e:
        surfaces = set(getattr(e, "candidates", ()) or ())
        if not surfaces:
            raise
        g_s = None
    verb = grounding.constraint_set
    if g_s is not None:
        said = g_s.constraint_set
        surfaces = {c.child for c in said - verb if c.relation == "on"}
        others = said
    else:
        others = frozenset()
    placed_by = [c for c in verb - others if c.relation in ("proximity", "side", "between")
                 and c.parent in world.names]
    for c in placed_by:
        for y in (c.child, c.child2):
            if y is None or y not in world.names:
                continue
            support = world.object(y).rests_on or FLOOR
            if support not in surfaces:
                where = "the floor" if support == FLOOR else support
                raise ManipulationError("conflict", f"{second} is not {surface}: {y} stands on {where}, so "
                                        f"{c.parent} next to it would not be {surface}", place)


def check_terse(grounding, world: WorldModel, floor_meant: bool) -> None:
    """A placement next to an object that does not rest on the floor, where the floor was said,
    is refused (its result would rest on that object's surface instead)."""
    if not floor_meant:
        return
    for c, _ in grounding.constraints:
        if c.relation in ("proximity", "side", "between") and c.parent in world.names:
            for y in (c.child, c.child2):
                if y is not None and y != FLOOR and world.object(y).rests_on is not None:
                    raise ManipulationError("not-a-surface", f"{c.parent} placed next to {y} rests on "
                                            f"{world.object(y).rests_on}, where {y} stands, not on the floor: "
                                            f"say where on the floor (e.g. next to an object on the floor)", y)


def check_used(grounding, world: WorldModel) -> None:
    """SPEC 9.6 for manipulation answers: every object a noun phrase grounded to is used by an
    explicit constraint, or is the support of an object the answer moves or places by ("get the
    can avoid the chair" must not drop the chair)."""
    from drake_dcg.language.errors import DroppedPhraseError
    from drake_dcg.language.request_forms import negated_touch_phrase  # "don't hit X": its implicit constraint

    explicit = [c for s in grounding.alternative_sets for c in s if not c.is_implicit_collision]
    used = {x for c in explicit for x in (c.parent, c.child, c.child2) if x}
    supports = {world.object(x).rests_on for x in used if x in world.names}
    used |= {s for s in supports if s}
    nps = [pg for pg in grounding.phrases if pg.label == "NP"]
    for pg in nps:
        if any(o is not pg and o.span[0] <= pg.span[0] and pg.span[1] <= o.span[1] and o.span != pg.span
               for o in nps):
            continue  # a landmark inside another phrase ("the can on the table"): that phrase is checked
        objects = {s.name for s, _ in pg.symbols if getattr(s, "kind", "object") == "object"}
        if objects and not objects & used and not negated_touch_phrase(grounding.instruction, pg.text):
            raise DroppedPhraseError(pg.text)
