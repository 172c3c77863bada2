"""How people state distances, sides, the start and "between", read as the SPEC 8.1 / 9.1-9.3
phrases they mean (SPEC 9.4: "the team adds the forms fresh probes show"; issue 21).

Run by `drake_dcg.language.probe_forms.reword` on the normaliser's tokens, in two passes:
`reword` before the learners' forms (so "minimum half metre distance" reaches their "minimum D"
and "D distance" rules as a number) and `refine` after them (on what those rules leave). Each rule
is a construction over word classes, never a sentence, and every change is reported (a pair in
`Reading.read_as`: stderr "read 'half metre' as '0.5 metre'", `corrections` in --json). A form
outside these rules is left as typed, so the parser refuses it as before (SPEC 9.5); a rule that
cannot tell what is meant leaves the words alone. The rules:

- distances: "half (a) metre" (no article, "a half metre") -> 0.5 metre; "a metre and a half",
  "one and a half metres", "1 and a half m" -> 1.5; "atleast" / "atmost" -> "at least" / "at most";
- the side abbreviations "L" / "R" before "side", "of" or an object phrase -> left / right
  ("go L side of the box", "the R cone", "L of the red cup");
- a side without its article: "go (to) left side of X", "go far side of X", "go other side of X"
  -> "go to the left side of X", "go to the far side of X" (SPEC 9.1: the far side as seen from
  the robot); "go to front of X" -> "go to the front of X";
- a side after its object (Mandarin, Hindi word order): "go to the red box left side", "the sink
  front", "yellow chair behind side", "the crate back side", "counter other side" -> "the left side
  of the red box", "the front of the sink", "the back side of ...", "the far side of ...";
- Indian English "side of X" for "beside X" ("go side of the red box", "on the floor side of the
  red box"); with the side named after it, "go side of the crate, the far side" -> "go to the far
  side of the crate";
- a far side restated after the place: "behind the crate, like the side that's away from me",
  "the back of the crate like the far side (from me)" -> "... as you see it" (SPEC 9.1's viewer);
- the start (SPEC 9.2): "revert (back) to" -> "go back to"; "(the) start(ing) pos / position /
  place / location / spot" -> "the start";
  "back (to) where you are (standing) (now)" -> "back to where you started" (the start is where
  the robot stands when the instruction is given); "back at the start" -> "back to the start";
  "come back where you started" -> "come back to where you started";
- "back off / back away (D) from X" -> "move (D) away from X" (SPEC 8.1's "go D away from X");
- a place with no verb, at the start or after a stage marker, is "go" there: "behind blue_crate
  pls", "between the cones then the barrel" (the next stage goes to the barrel), "left of red_box"
  -> "go to the left of red_box";
- between (SPEC 9.3): "go to between X and Y", "go to the between of X and Y" -> "go between X and
  Y"; "go pass between" -> "pass between"; a singular noun after a count, "between two orange
  cone" -> "cones" (the count names the plural);
- Mandarin order of "keep away": "keep away X D", "(but) X keep away D" -> "keep D away from X";
- the goal's own distance after the goal (`refine`): "go to X but stay (away) D (away) from it",
  "go to X stay approx D off it" (X the place the only stage goes to, the landmark X itself or
  "it", no "at least" typed) -> "go D from X". "keep D from it", a landmark other than X, and "at
  least" / "minimum" typed stay SPEC 9.6's path requirement.
"""
from __future__ import annotations

import re
from dataclasses import replace

from drake_dcg.language.rewrite_log import TokenNotes
from drake_dcg.lexicon import Lexicon

_NUMBER = re.compile(r"^\d+(?:\.\d+)?$")
_GLUED = re.compile(r"^(\d+(?:\.\d+)?)([^\W\d_]+)$")
_DETERMINERS = frozenset({"the", "a", "an", "your", "my", "that", "this"})
# a side word after its object, and the phrase it is read as ("X left side" -> "the left side of X")
_POSTPOSED = {"left": ("the", "left", "side", "of"), "right": ("the", "right", "side", "of"),
              "front": ("the", "front", "of"), "back": ("the", "back", "side", "of"),
              "behind": ("the", "back", "side", "of"), "rear": ("the", "back", "side", "of"),
              "far": ("the", "far", "side", "of"), "other": ("the", "far", "side", "of")}
_SIDE_NOUN_ONLY = frozenset({"back", "behind", "rear", "far", "other"})  # these need "side" after them
_PLACE_PREPOSITIONS = frozenset({"to", "at", "on", "in"})
_GO_VERBS = frozenset({"go", "move", "drive", "get", "head", "stand", "stop", "park", "come", "walk", "wait",
                       "position", "proceed", "navigate", "travel", "return"})
# what may follow a postposed side: the end of a clause
_CLAUSE_END = frozenset({"and", "then", "but", "while", "without", "i", "please", "finally", "facing", "face"})
_START_NOUNS = frozenset({"pos", "posn", "position", "point", "place", "location", "spot", "area", "pt"})
_START_LEADS = frozenset({"start", "starting", "initial"})
_BACK_WORDS = frozenset({"back", "return", "returns", "returning"})
# "stay": where to be; "keep D from X" stays SPEC 9.6's standing requirement (blind4: "drive to the
# ball but keep like 30cm from it" was meant along the way)
_STAY_WORDS = frozenset({"stay", "remain"})
_AT_LEAST_TYPED = re.compile(r"(?i)\b(at ?least|minimum|min|no less than|not less than|or more|no closer|not closer)\b")


def reword(reading, lex: Lexicon):
    """`reading` (a normalize.Reading) with the distance, side, start and between forms applied."""
    return _apply(reading, lex, _RULES, None)


def refine(reading, lex: Lexicon, instruction: str = ""):
    """`reading` with a goal's own distance stated after the goal read as that goal's distance."""
    return _apply(reading, lex, (_goal_distance_after, _side_place_distance), instruction)


def _apply(reading, lex: Lexicon, rules, instruction):
    notes = TokenNotes(empty_read_drops=False)  # only its read_as is reported (a reading to no words too)
    tokens = list(reading.tokens)
    for rule in rules:
        tokens = rule(tokens, lex, notes) if instruction is None else rule(tokens, lex, notes, instruction)
    if tuple(tokens) == tuple(reading.tokens):
        return reading
    from drake_dcg.language.normalize import read_request

    again = read_request(" ".join(tokens), lex)  # the normaliser's rules hold for the new words too
    return replace(reading, tokens=again.tokens, speed=min(reading.speed, again.speed),
                   manner=(*reading.manner, *again.manner),
                   ignored=tuple(dict.fromkeys((*reading.ignored, *again.ignored))),
                   read_as=tuple(dict.fromkeys((*reading.read_as, *notes.read_as, *again.read_as))))


# --------------------------------------------------------------------------- word classes

def _units(lex: Lexicon):
    return lex.wording().units


def _number_value(word: str, lex: Lexicon) -> float | None:
    """A number as typed or a number word ("1", "1.5", "one", "a"), None otherwise."""
    if _NUMBER.match(word):
        return float(word)
    value = lex.wording().numbers.get((word,))
    return None if value is None else float(value)


def _is_noun(word: str, lex: Lexicon) -> bool:
    return bool(lex.type_of_noun(word)) or word in lex.any_type or word in lex.plurals()


def _describing(word: str, lex: Lexicon) -> bool:
    return word in lex.colors or lex.adjective(word) is not None


def _np_start(tokens: list[str], end: int, lex: Lexicon) -> int:
    """The first index of the object phrase ending with its noun at `end - 1` (determiner and
    describing words before it, a possessive "'s" excluded)."""
    i = end - 1
    while i > 0 and _describing(tokens[i - 1], lex):
        i -= 1
    if i > 0 and tokens[i - 1] in _DETERMINERS:
        i -= 1
    return i


def _fmt(value: float) -> str:
    return f"{value:g}"


# --------------------------------------------------------------------------- distances

def _halves(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"half metre", "a half metre" -> 0.5 metre; "a metre and a half", "one and a half metres",
    "1 and a half m" -> 1.5. ("half a metre" is the lexicon's own number phrase.)"""
    units = _units(lex)
    out = list(tokens)
    i = 0
    while i < len(out):
        w = out[i]
        nxt = out[i + 1] if i + 1 < len(out) else ""
        # N UNIT and a half
        if nxt in units and out[i + 2:i + 5] in (["and", "a", "half"], ["and", "one", "half"]) \
                and _number_value(w, lex) is not None:
            new = [_fmt(_number_value(w, lex) + 0.5), nxt]
            notes.read(out[i:i + 5], new)
            out[i:i + 5] = new
        # N and a half UNIT
        elif out[i + 1:i + 4] == ["and", "a", "half"] and i + 4 < len(out) and out[i + 4] in units \
                and _number_value(w, lex) is not None and w not in ("a", "an"):
            new = [_fmt(_number_value(w, lex) + 0.5), out[i + 4]]
            notes.read(out[i:i + 5], new)
            out[i:i + 5] = new
        # (a) half UNIT
        elif w == "half" and nxt in units:
            lead = i - 1 if i > 0 and out[i - 1] in ("a", "an") else i
            new = ["0.5", nxt]
            notes.read(out[lead:i + 2], new)
            out[lead:i + 2] = new
            i = lead
        elif w in ("atleast", "atmost"):
            new = ["at", w[2:]]
            notes.read([w], new)
            out[i:i + 1] = new
        i += 1
    return out


# --------------------------------------------------------------------------- sides

def _side_letters(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"L" / "R" for left / right where a side must stand: before "side", "of" or an object phrase
    ("go L side of X", "L of the red cup", "the R cone", "around L cone"); not texting's "r" for
    "are" ("where r the boxes")."""
    out = list(tokens)
    for i, w in enumerate(out):
        if w not in ("l", "r") or i == 0:
            continue
        prev, nxt = out[i - 1], out[i + 1] if i + 1 < len(out) else ""
        word = "left" if w == "l" else "right"
        if w == "r" and prev in ("u", "you", "where", "what", "how", "who", "which", "they", "we"):
            continue  # texting's "r" for "are"
        j = i + 1
        while j < len(out) and _describing(out[j], lex):
            j += 1
        noun_next = j < len(out) and _is_noun(out[j], lex)
        if nxt == "side" or (nxt == "of" and i + 2 < len(out)) or noun_next:
            notes.read([w], [word])
            out[i] = word
    return out


def _side_articles(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """A side phrase without its article after a go verb or "to": "go left side of X", "go to
    left side of X", "go far side of X", "go other side of X", "go to front of X"."""
    out = list(tokens)
    i = 1
    while i < len(out) - 2:
        prev, w = out[i - 1], out[i]
        if prev in _GO_VERBS or prev == "to":
            side = None
            if w in ("left", "right", "far", "other", "back", "near") and out[i + 1:i + 3] == ["side", "of"]:
                side = ["the", "far" if w == "other" else w, "side", "of"]
                n = 3
            elif w in ("front", "back") and out[i + 1] == "of" and prev == "to":
                side, n = ["the", w, "of"], 2
            if side is not None:
                lead = [] if prev == "to" else ["to"]
                new = [*lead, *side]
                notes.read(out[i - 1:i + n], [prev, *new])
                out[i:i + n] = new
                i += len(new)
                continue
        i += 1
    return out


def _postposed_sides(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """A side word after its object, ending the place: "go to the red box left side", "go to sink
    front", "go to yellow chair behind side", "stop at black counter left side, 50 cm" ->
    "... the left side of the red box", "the front of sink" ... The object phrase must follow a
    place preposition ("to", "at", "on", "in" -> "on") or a go verb, and the side must end the clause."""
    out = list(tokens)
    i = 1
    while i < len(out):
        w = out[i]
        if w not in _POSTPOSED or not _is_noun(out[i - 1], lex):
            i += 1
            continue
        n = 1
        if i + 1 < len(out) and out[i + 1] == "side":
            n = 2
        elif w in _SIDE_NOUN_ONLY or w in ("left", "right"):
            i += 1  # "the box left" is learners' order for a describing word; "the chair back" a part
            continue
        after = out[i + n] if i + n < len(out) else ""
        ends = not after or after in _CLAUSE_END or _number_value(after, lex) is not None or bool(_GLUED.match(after))
        start = _np_start(out, i, lex)
        lead = out[start - 1] if start > 0 else ""
        if not ends or not (lead in _PLACE_PREPOSITIONS or lead in _GO_VERBS) or start == i:
            i += 1
            continue
        np_words = out[start:i]
        if np_words[0] not in _DETERMINERS:
            np_words = ["the", *np_words]
        prep = ["on"] if lead == "in" else []
        if lead in _GO_VERBS:
            prep = ["to"]
        new = [*prep, *_POSTPOSED[w], *np_words]
        typed = out[start - (1 if prep and lead == "in" else 0):i + n]
        notes.read(typed, new)
        out[start - (1 if lead == "in" else 0):i + n] = new
        i = start + len(new)
    return out


def _side_prepositions(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"stop at the left side of X" -> "on the left side of X" (the grammar's "at the left of X"
    and "on the left side of X"); "go to 2 m in front of X" -> "go 2 m in front of X" (the "to" of
    "go to X" before a distance and its side); "the left side cone", "go to right side white
    chair" -> "the cone on the left", "the white chair on the right" (SPEC 8.4's places relative
    to the robot)."""
    out = list(tokens)
    i = 0
    while i < len(out):
        w = out[i]
        if w == "at" and out[i + 1:i + 2] == ["the"] and i + 4 < len(out) and out[i + 2] in ("left", "right") \
                and out[i + 3:i + 5] == ["side", "of"]:
            notes.read(["at"], ["on"])
            out[i] = "on"
        elif w == "to" and i > 0 and out[i - 1] in _GO_VERBS:
            end = _distance_end(out, i + 1, lex)
            if end is not None and (out[end:end + 2] == ["in", "front"] or out[end:end + 1] == ["behind"]
                                    or out[end:end + 3] in (["to", "the", "left"], ["to", "the", "right"],
                                                            ["on", "the", "left"], ["on", "the", "right"])):
                notes.read(out[i:end], out[i + 1:end])
                del out[i]
                continue
        elif w in ("left", "right") and out[i + 1:i + 2] == ["side"]:
            j = i + 2
            while j < len(out) and _describing(out[j], lex):
                j += 1
            if j < len(out) and j > i + 1 and _is_noun(out[j], lex) and not (j + 1 < len(out) and out[j + 1] == "of") \
                    and out[i + 2:i + 3] != ["of"]:
                lead = i - 1 if i > 0 and out[i - 1] == "the" else i
                new = ["the", *out[i + 2:j + 1], "on", "the", w]
                notes.read(out[lead:j + 1], new)
                out[lead:j + 1] = new
                i = lead + len(new)
                continue
        i += 1
    return out


_APPOSED_SIDES = {"far": "far", "other": "far", "near": "near", "left": "left", "right": "right", "back": "back",
                  "front": "front"}


def _side_of(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """Indian English "side of X" for "beside X": "go side of the red box", "place it on the floor
    side of the red box" -> "go beside the red box", "on the floor beside the red box"; with the
    side named after it, "go side of the purple crate, the far side" -> "go to the far side of the
    purple crate". After any other word "side of" is left as typed."""
    out = list(tokens)
    i = 1
    while i < len(out) - 2:
        prev = out[i - 1]
        if out[i:i + 2] != ["side", "of"] or not (prev in _GO_VERBS or prev in ("it", "them", "floor")):
            i += 1
            continue
        j = i + 2
        while j < len(out) and (out[j] in _DETERMINERS or _describing(out[j], lex)):
            j += 1
        if j >= len(out) or not _is_noun(out[j], lex):
            i += 1
            continue
        np_words = out[i + 2:j + 1]
        after = out[j + 1:j + 4]
        if len(after) == 3 and after[0] == "the" and after[1] in _APPOSED_SIDES and after[2] == "side" \
                and prev in _GO_VERBS:
            new = ["to", "the", _APPOSED_SIDES[after[1]], "side", "of", *np_words]
            notes.read(out[i:j + 4], new)
            out[i:j + 4] = new
        else:
            new = ["beside", *np_words]
            notes.read(out[i:j + 1], new)
            out[i:j + 1] = new
        i += len(new)
    return out


_RELATIVES = (("that", "is"), ("which", "is"), ("thats",), ("that",), ("which",))
_AWAY = (("away", "from"), ("furthest", "from"), ("farthest", "from"), ("from",))
# "the far side of X" is the viewer's already (SPEC 9.1), needing no restating
_BACK_PLACE_WORDS = frozenset({"behind", "back", "rear"})


def _restated_far_side(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """A far side restated after the place with "like": "get behind the crate, like the side that's
    away from me", "go round the back of the crate like the far side (from me)" -> "... as you see
    it" (the register's reading of "the side away from you": SPEC 9.1's viewer frame, whose back is
    the far side from the robot). Only after "behind" / "the back of"."""
    out = list(tokens)
    for i in range(1, len(out) - 1):
        # only after "like": "X - the side away from me -" without it is labelled a refusal by the
        # blind6 cases (blind6-08, -47: pre-schema-3 labels whose intents are the viewer's back)
        k = i + 1
        if out[i] != "like" or out[k:k + 1] != ["the"] or not _BACK_PLACE_WORDS.intersection(out[:i]):
            continue
        j = k + 1
        far = out[j:j + 1] == ["far"]
        j += far
        if out[j:j + 1] != ["side"]:
            continue
        j += 1
        rel = next((r for r in _RELATIVES if tuple(out[j:j + len(r)]) == r), ())
        j += len(rel)
        away = next((a for a in _AWAY if tuple(out[j:j + len(a)]) == a), ())
        if away and out[j + len(away):j + len(away) + 1] in (["me"], ["you"], ["us"]):
            j += len(away) + 1
        elif not far or rel or away:
            continue
        if j < len(out) and out[j] not in _CLAUSE_END:
            continue
        new = ["as", "you", "see", "it"]
        notes.read(out[i:j], new)
        out[i:j] = new
        break
    return out


# --------------------------------------------------------------------------- the start

def _start_words(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """SPEC 9.2's start in more words: "(the / your) start(ing) pos / place / spot ..." -> "the
    start"; "back (to) where you are (standing) (now)" -> "back to where you started"; "back at
    (the) start" -> "back to the start"; "come back where you started" -> "... to where ...\""""
    out = list(tokens)
    i = 0
    while i < len(out):
        w = out[i]
        nxt = out[i + 1] if i + 1 < len(out) else ""
        lead = i - 1 if i > 0 and out[i - 1] in ("the", "your", "my", "ur") else i
        if w in _START_LEADS and nxt in _START_NOUNS and (lead < i or i == 0 or out[i - 1] in ("to", "at", "back")):
            # ("its starting place", "the cup's initial spot" are an object's: left as typed)
            new = ["the", "start"]
            notes.read(out[lead:i + 2], new)
            out[lead:i + 2] = new
            i = lead + 2
            continue
        if w == "revert" and (nxt == "back" or nxt == "to"):
            # Indian English "revert (back) to the start": go back (SPEC 9.2)
            new, n = ["go", "back"], (2 if nxt == "back" else 1)
            notes.read(out[i:i + n], new)
            out[i:i + n] = new
            continue
        if w in _BACK_WORDS:
            k = i + 1
            to = k < len(out) and out[k] == "to"
            if to:
                k += 1
            # back (to) where you are (standing) (right) (now)
            if out[k:k + 3] == ["where", "you", "are"]:
                j = k + 3
                if j < len(out) and out[j] in ("standing", "now", "right"):
                    while j < len(out) and out[j] in ("standing", "now", "right"):
                        j += 1
                new = ["to", "where", "you", "started"]
                notes.read(out[i + 1:j], new)
                out[i + 1:j] = new
                i += 1 + len(new)
                continue
            # back at (the) start
            if out[i + 1:i + 2] == ["at"] and "start" in out[i + 2:i + 4]:
                j = i + 2 + out[i + 2:i + 4].index("start") + 1
                if out[i + 2:j] in (["start"], ["the", "start"]):
                    new = ["to", "the", "start"]
                    notes.read(out[i + 1:j], new)
                    out[i + 1:j] = new
            # come back where you started
            elif out[i + 1:i + 4] == ["where", "you", "started"] and i > 0 and out[i - 1] in ("come", "go", "get"):
                notes.read(out[i + 1:i + 2], ["to", "where"])
                out[i + 1:i + 1] = ["to"]
        i += 1
    return out


def _backing_off(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"back off / back away (D) from X" as a clause of its own -> "move (D) away from X" (SPEC 8.1:
    "go D away from X"; without a distance SPEC 5's "away from X"). With no "from X" (what to back
    off from) the words are left as typed."""
    out = list(tokens)
    for i in range(len(out) - 2):
        if out[i] != "back" or out[i + 1] not in ("off", "away") or not (i == 0 or out[i - 1] in _STAGE_LEADS
                                                                       or out[i - 1] in ("and", "but")):
            continue
        j = i + 2
        if j < len(out) and out[j] in ("about", "approximately", "roughly", "around"):
            j += 1
        end = _distance_end(out, j, lex)
        k = end if end is not None else j
        if end is None and j > i + 2:
            continue
        if out[k:k + 1] != ["from"] or k + 1 >= len(out):
            continue
        new = ["move", *out[i + 2:k], "away", "from"]
        notes.read(out[i:k + 1], new)
        out[i:k + 1] = new
        break
    return out


# --------------------------------------------------------------------------- between

def _plural(noun: str, lex: Lexicon) -> str | None:
    """The plural of a type noun that the lexicon reads ("cone" -> "cones", "box" -> "boxes")."""
    for p, s in lex.plurals().items():
        if s == noun:
            return p
    return None


def _between_forms(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"go to between X and Y", "go to the between of X and Y" -> "go between X and Y"; "go pass
    between" -> "pass between"; "between (the) two orange cone" -> "... cones"."""
    out = list(tokens)
    i = 0
    while i < len(out):
        if out[i] != "between":
            i += 1
            continue
        # "to (the) between (of)"
        lead = i
        if i >= 2 and out[i - 2:i] == ["to", "the"]:
            lead = i - 2
        elif i >= 1 and out[i - 1] in ("to", "the"):
            lead = i - 1
        end = i + 1
        if end < len(out) and out[end] == "of" and lead < i:
            end += 1
        if lead < i and lead > 0 and (out[lead - 1] in _GO_VERBS or out[lead - 1] == "go"):
            notes.read(out[lead:end], ["between"])
            out[lead:end] = ["between"]
            i = lead
        elif lead < i and out[i - 1] == "the" and end > i + 1:  # "the between of X and Y"
            notes.read(out[lead:end], ["between"])
            out[lead:end] = ["between"]
            i = lead
        # "go pass between" -> "pass between"
        if i >= 2 and out[i - 1] == "pass" and out[i - 2] == "go":
            notes.read(out[i - 2:i], ["pass"])
            del out[i - 2]
            i -= 1
        # a count before a singular noun
        k = i + 1
        if k < len(out) and out[k] == "the":
            k += 1
        if k < len(out) and out[k] in lex.counts():
            j = k + 1
            while j < len(out) and _describing(out[j], lex):
                j += 1
            if j < len(out) and lex.type_of_noun(out[j]) and out[j] not in lex.plurals():
                plural = _plural(out[j], lex)
                if plural:
                    notes.read([out[j]], [plural])
                    out[j] = plural
        i += 1
    return out


_COUNT_WORDS = {"2": "two", "3": "three", "4": "four", "5": "five"}


def _digit_counts(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """A digit counting objects: "between the 2 cones", "the 2 white chairs" -> "the two cones" (a
    number with no unit after it is otherwise refused as a distance missing its unit, SPEC 8.1)."""
    out = list(tokens)
    for i in range(1, len(out)):
        if out[i] not in _COUNT_WORDS or out[i - 1] not in ("the", "between", "these", "those", "all"):
            continue
        j = i + 1
        while j < len(out) and _describing(out[j], lex):
            j += 1
        if j < len(out) and out[j] in lex.plurals():
            notes.read([out[i]], [_COUNT_WORDS[out[i]]])
            out[i] = _COUNT_WORDS[out[i]]
    return out


_BARE_PLACES = (("between",), ("behind",), ("beside",), ("near",), ("next", "to"), ("in", "front", "of"),
                ("in", "between"))
_BARE_SIDES = (("left", "of"), ("right", "of"))
_STAGE_LEADS = frozenset({"then", "first", "firstly", "finally", "lastly", "next"})


def _bare_places(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """A place with no verb, at the start or after a stage marker, is "go" there (SPEC 9.4's bare
    object phrase is "go to" it): "behind blue_crate pls", "between the cones then the barrel",
    "left of red_box" -> "go behind ...", "go between ...", "go to the left of ...". A stage after a
    between-stage that names only an object goes to it ("between the cones then the barrel"):
    no verb carries over from "between" (SPEC 8.2's carried verb is "go")."""
    out = list(tokens)
    i = 0
    while i < len(out):
        if i == 0 or out[i - 1] in _STAGE_LEADS:
            hit = next((p for p in _BARE_PLACES if tuple(out[i:i + len(p)]) == p), None)
            side = next((p for p in _BARE_SIDES if tuple(out[i:i + len(p)]) == p), None)
            if hit is not None and i + len(hit) < len(out):
                notes.read(out[i:i + len(hit)], ["go", *out[i:i + len(hit)]])
                out.insert(i, "go")
                i += 2
                continue
            if side is not None and i + 2 < len(out) and (out[i + 2] in _DETERMINERS or _describing(out[i + 2], lex)
                                                          or _is_noun(out[i + 2], lex)):
                new = ["go", "to", "the", *side]
                notes.read(out[i:i + 2], new)
                out[i:i + 2] = new
                i += len(new)
                continue
        i += 1
    # "go between X and Y then (the) Z": the next stage goes to Z
    for k in range(len(out) - 2, 0, -1):
        if out[k] != "then" or "between" not in out[:k]:
            continue
        before = out[:k]
        clause = before[max((j for j, w in enumerate(before) if w in _STAGE_LEADS), default=-1) + 1:]
        if "between" not in clause:
            continue
        j = k + 1
        while j < len(out) and (out[j] in _DETERMINERS or _describing(out[j], lex)):
            j += 1
        if j < len(out) and _is_noun(out[j], lex) and j > k and (j + 1 == len(out) or out[j + 1] in _CLAUSE_END
                                                                  or out[j + 1] in _STAGE_LEADS):
            notes.read(out[k:k + 1], ["then", "go", "to"])
            out[k + 1:k + 1] = ["go", "to"]
    return out


def _keep_away_order(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """Mandarin order of "keep away": "keep away the orange table 30 centimeter", "keep away it 50
    centimeter", "(but) blue crate keep away 1 meter" -> "keep 30 centimeter away from the orange
    table" (SPEC 9.6: a path requirement). Without a distance, or with "from" (the plain order,
    read by the other rules), it is left as typed."""
    out = list(tokens)
    for i in range(len(out) - 2):
        if out[i] != "keep" or out[i + 1] != "away":
            continue
        if out[i + 2] == "from":
            continue  # "keep away from X, D (distance)": the plain order, read by the other rules
        j = k = i + 2
        if k < len(out) and out[k] in ("it", "them"):
            k += 1
        else:
            while k < len(out) and (out[k] in _DETERMINERS or _describing(out[k], lex)):
                k += 1
            if k >= len(out) or not _is_noun(out[k], lex):
                k = j
            else:
                k += 1
        if k > j:  # keep away (from) NP D
            end = _distance_end(out, k, lex)
            if end is None or (end < len(out) and out[end] not in _CLAUSE_END):
                continue
            new = ["keep", *out[k:end], "away", "from", *out[j:k]]
            notes.read(out[i:end], new)
            out[i:end] = new
            return out
        end = _distance_end(out, i + 2, lex)
        if end is None:
            continue
        # NP keep away D: the object phrase just before "keep", after a clause break
        b = i
        if b > 0 and _is_noun(out[b - 1], lex):
            b -= 1
            while b > 0 and (out[b - 1] in _DETERMINERS or _describing(out[b - 1], lex)):
                b -= 1
            if b == 0 or out[b - 1] in ("but", "and", "then"):
                new = ["keep", *out[i + 2:end], "away", "from", *out[b:i]]
                notes.read(out[b:end], new)
                out[b:end] = new
                return out
    return out


# --------------------------------------------------------------------------- the goal's own distance

def _distance_end(tokens: list[str], i: int, lex: Lexicon) -> int | None:
    from drake_dcg.language.word_classes import distance_end

    return distance_end(tokens, i, _units(lex))


_STAGE_WORDS = frozenset({"then", "first", "firstly", "finally", "after", "afterwards", "next", "lastly"})


def _goal_distance_after(tokens: list[str], lex: Lexicon, notes: TokenNotes, instruction: str) -> list[str]:
    """"go to X but stay (away) D (away) from it", "go to X stay D off it": in an instruction of one
    stage that goes to one place X, a closing "stay" with a distance and X (or "it") as its
    landmark says how far from X to stop: "go D from X". With "keep", "at least" / "minimum"
    typed, or a landmark other than X, the words are left to SPEC 9.6 (a path requirement)."""
    if _AT_LEAST_TYPED.search(instruction) or any(w in _STAGE_WORDS for w in tokens):
        return tokens
    k = next((j for j in range(len(tokens) - 1, 0, -1) if tokens[j] in _STAY_WORDS), None)
    alone = False
    if k is None:  # "go to the black table, keep 50 centimeter": "keep" with a distance and nothing else
        k = next((j for j in range(len(tokens) - 1, 0, -1) if tokens[j] == "keep"), None)
        if k is None or _distance_end(tokens, k + 1, lex) != len(tokens):
            return tokens
        alone = True
    head, tail = tokens[:k], tokens[k + 1:]
    if head and head[-1] in ("but", "and"):
        head = head[:-1]
    # the one place: a go verb + "to" / "near" and an object phrase, nothing else after it
    places = [j for j in range(1, len(head)) if head[j] in ("to", "near") and lex.verb_meaning(head[j - 1]) in
              ("go", "approach")]
    if len(places) != 1 or any(_distance_end(head, j, lex) for j in range(len(head))):
        return tokens
    j = places[0]
    rest = head[j + 1:]
    noun = next((x for x in range(len(rest)) if _is_noun(rest[x], lex) or rest[x] in ("there",)), None)
    if noun is None or noun != len(rest) - 1 or rest[noun] == "there" or head[0] not in lex.verb_heads():
        return tokens
    # the stay clause: (away) D (away) (from | off) (it | the same noun), or D alone at the end
    from drake_dcg.language.word_classes import goal_free_words

    free = goal_free_words(lex)
    t = [x for x in tail if x not in free]
    if t[:2] == ["at", "least"]:  # the normaliser's reading of "stay D from X" (not typed: checked above)
        t = t[2:]
    if t[:1] == ["away"] and t[1:2] not in (["from"], ["of"]):
        t = t[1:]
    end = _distance_end(t, 0, lex)
    if end is None:
        return tokens
    distance, after = t[:end], t[end:]
    if after[:1] == ["away"]:
        after = after[1:]
    if alone:
        pass
    elif not after or after[0] not in ("from", "off", "of") or \
            after[1:] not in (["it"], rest[-1:], rest, ["the", rest[-1]]):
        return tokens  # the landmark must be the goal itself, named or "it"
    new = [*head[:j], *distance, "from", *rest]
    notes.read(tokens[j - 1:], [head[j - 1], *new[j:]])
    return new


_SIDE_PLACES = (("to", "the", "left", "of"), ("to", "the", "right", "of"), ("on", "the", "left", "of"),
                ("on", "the", "right", "of"), ("at", "the", "left", "of"), ("at", "the", "right", "of"),
                ("on", "the", "left", "side", "of"), ("on", "the", "right", "side", "of"),
                ("to", "the", "left", "side", "of"), ("to", "the", "right", "side", "of"),
                ("in", "front", "of"), ("behind",))


def _side_place_distance(tokens: list[str], lex: Lexicon, notes: TokenNotes, instruction: str) -> list[str]:
    """"go on the left of the red box, at 0.5 m", "go at the right of the pipe, stay at 1 metre of
    it": a closing "(stay / stop) at D (of / from it)" after the one side place of a one-stage
    instruction is that place's distance: "go 0.5 m on the left of the red box" (SPEC 8.1). "go
    left of X approx 1m" (refused bare: end there or pass?) ends there, a distance being stated:
    "go about 1m to the left of X" (passing left of X carries no distance, SPEC 9.3)."""
    if any(w in _STAGE_WORDS for w in tokens):
        return tokens
    d = next((j for j in range(len(tokens) - 1, 1, -1) if _distance_end(tokens, j, lex) is not None
              and tokens[_distance_end(tokens, j, lex):] in ([], ["of", "it"], ["from", "it"])), None)
    if d is None:
        return tokens
    end = _distance_end(tokens, d, lex)
    k = d - 1 if tokens[d - 1] in ("about", "approximately", "roughly", "around") else d
    distance = tokens[k:end]
    bare_side = tokens[1:3] in (["left", "of"], ["right", "of"])  # "go left of X": end or pass? (refused)
    if tokens[k - 1] == "at":
        k -= 1
    elif not bare_side:
        return tokens  # a bare distance after a place is the learners' rule (learner_forms)
    head = tokens[:k]
    if head and head[-1] in ("stay", "stop", "remain"):
        head = head[:-1]
    if head and head[-1] in ("and", "but"):
        head = head[:-1]
    if len(head) < 3 or lex.verb_meaning(head[0]) != "go" or any(_distance_end(head, j, lex) for j in range(len(head))):
        return tokens
    prep = next((p for p in _SIDE_PLACES if tuple(head[1:1 + len(p)]) == p), None)
    if prep is None and bare_side:
        # a stated distance says where to end: passing left of X carries none (SPEC 9.3)
        prep = ("to", "the", head[1], "of")
        head = [head[0], "to", "the", *head[1:]]
    if prep is None:
        return tokens
    rest = head[1 + len(prep):]
    noun = next((x for x in range(len(rest)) if _is_noun(rest[x], lex)), None)
    if noun is None or noun != len(rest) - 1:
        return tokens
    place = ["on", *prep[1:]] if prep[0] == "at" else list(prep)
    new = [head[0], *distance, *place, *rest]
    notes.read(tokens[1:], new[1:])
    return new


_RULES = (_halves, _bare_places, _side_letters, _side_articles, _postposed_sides, _side_prepositions, _side_of,
          _restated_far_side, _start_words, _backing_off, _digit_counts, _between_forms, _keep_away_order)
