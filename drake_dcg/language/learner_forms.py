"""Forms of German-, Spanish- and French-speaking learners of English, read as meant (SPEC 9.4:
"the team adds the ones fresh probes show"; blind11 Spanish L1, blind15 German L1).

Run by `drake_dcg.language.probe_forms.reword` on the normaliser's tokens. Each rule is a
construction, not a sentence, and every change is reported: a phrase read as another is a pair in
`Reading.read_as` (stderr "read 'until' as 'to'", `corrections` in `--json`), a word dropped is
listed in `Reading.ignored`. The rewritten words are read by the normaliser again, so its rules
(SPEC 9.6's avoidance wording, "stay D from X") hold for them too. A form outside these rules is
left as typed, so the parser refuses it as before (SPEC 9.5). The rules (`_RULES`, in order):

- words of the first language, from the lexicon's `learners.words` table (by language; never
  guessed): "Tisch" -> table, "mesa negra" -> black table, "bitte" / "por favor" dropped;
- "the box of color red", "the red-coloured box" -> "the red box"; "the more small box" -> "the
  smaller box"; "the box little yellow" -> "the little yellow box", "... then the big" -> "the big
  one"; "the chair that stands near X" -> "that is near X";
- "and then you touch it" -> "and then touch it"; "without to touch X", "not to touch X", "turn to
  see X"; "but without touching X" -> "without touching X";
- a decimal comma before a unit: "0,5 m" -> 0.5 m when one or two digits follow the comma
  ("1,000 m" stays refused: a thousands separator or a decimal comma is not guessed);
- "minimum / min D" -> "at least D", "maximum D" -> "at most D"; "D distance" -> "D"; "at a
  distance of D" -> "D"; "D more or less" -> "about D"; `learners.ignored` ("all the time");
- "until" for "to": "go until the box", "go until it"; before a distance or "here" it is ignored;
- a side "from" / "to" X for "of" X: "in front from", "on the left side from", "behind from",
  "in front to"; "the side left of X" -> "the left side of X"; "the cone on the left side" (no
  "of" after it) -> "the cone on the left"; "stop / go 1 m before X" -> "in front of X";
- a reflexive "you": "bring / put / move / approach you(rself) to / behind / near X" -> "go ...",
  "turn you to X" -> "turn to X";
- "make a stop" (also "make there a stop") -> "stop" (SPEC 8.4: "stop" with a place is "go");
  a closing "and stop (there / after)" is dropped (reported); a learner's stop in front of a
  fronted object (chair, couch, sink, fridge) faces it (docs/language.md, "Learners' English");
- verb-final order: "(you must) to the fridge drive", "the red cup on the shelf put" -> the verb
  first in its clause; a clause-leading "there" (the place just named) is dropped;
- a verbless stage after a stage marker: "first to X, then to Y" -> "first go to X, then go to Y";
- bare negation: "not touch X" -> "don't touch X"; "not drive / run over X" -> "without touching
  X"; "(don't / not) pass near / over X" -> "while staying away from X";
- a distance after its place: "go near the box, 0.3 m" -> "go 0.3 m from the box"; a closing
  "stop at D" of a one-stage instruction with one place: that place's distance;
- "put / leave X in the shelf / table / floor" -> "on" (a box stays a container: refused).

Run-together scene words ("redbox", "woodtable") are split by `compound_readings`, which the
front end tries with the spelling readings of SPEC 9.5 (a split is used only when it grounds, and
is reported as a correction).
"""
from __future__ import annotations

import re
from dataclasses import replace

from drake_dcg.language.rewrite_log import TokenNotes, lexicon_section, longest_first, once_per_lexicon
from drake_dcg.language.word_classes import passes_without_destination
from drake_dcg.lexicon import Lexicon, LexiconError

# A decimal comma with one or two digits after it, before a unit (glued or not): "0,5", "1,25m".
_DECIMAL_COMMA = re.compile(r"^(\d+),(\d{1,2})([^\W\d_]*)$")
_NUMBER = re.compile(r"^\d+(?:\.\d+)?$")
_GLUED_DISTANCE = re.compile(r"^(\d+(?:\.\d+)?)([^\W\d_]+)$")
_SIDE_WORDS = frozenset({"front", "left", "right", "side"})
_FROM_DROPPED = frozenset({"behind", "beside", "near"})
_REFLEXIVE = frozenset({"you", "yourself"})
_PLACE_ONESELF = frozenset({"put", "place", "position", "set", "stand"})
_REFLEXIVE_GO = frozenset({"bring", "put", "place", "set", "position", "move", "drive", "get", "approach"})
_PLACE_AFTER_YOU = frozenset({"to", "in", "at", "behind", "near", "next", "beside", "by", "between", "close",
                              "on", "toward", "towards", "nearby"})
_CLAUSE_BREAK = frozenset({"and", "then", "but", "finally", "afterwards"})
_CLAUSE_LEAD = frozenset({"first", "firstly", "then", "finally", "and", "also", "please", "next", "not", "but"})
_NEGATED_NOT_AFTER = frozenset({"do", "does", "did", "will", "must", "should", "can", "could", "would", "n't"})
_OVER_VERBS = frozenset({"drive", "run", "pass", "go", "roll", "ride", "move"})
_STOP_AFTER = frozenset({"there", "here", "after", "afterwards"})
_FACING = frozenset({"face", "facing", "faces", "look", "looking", "turn", "turning", "orient"})
_PUT_VERBS = frozenset({"put", "place", "leave", "drop", "set", "stack", "lay", "bring", "carry", "move"})
_SURFACE_TYPES = frozenset({"table", "shelf"})
_STAY = frozenset({"keep", "stay", "keeping", "staying", "remain"})
_PLACES_FROM = {("near",): ("from",), ("to",): ("from",), ("next", "to"): ("from",), ("close", "to"): ("from",),
                ("by",): ("from",), ("beside",): ("from",), ("away", "from"): ("away", "from"), ("from",): ("from",),
                ("far", "from"): ("from",), ("far", "of"): ("from",), ("away", "of"): ("away", "from")}


def reword(reading, lex: Lexicon, reread):
    """`reading` (a normalize.Reading) with the learners' forms applied and each change reported;
    `reread` (normalize.read_request, passed in: normalize runs regional_forms, which uses this
    module's tables) reads the rewritten words again."""
    notes = TokenNotes()
    tokens = list(reading.tokens)
    for rule in _RULES:
        triggers = _TRIGGERS.get(rule)
        commas = rule is _decimal_comma and any("," in t for t in tokens)
        if triggers is None or triggers.intersection(tokens) or commas:
            tokens = rule(tokens, lex, notes)
    if not notes.read_as and not notes.ignored and tuple(tokens) == tuple(reading.tokens):
        return reading
    # the words as rewritten are read by the normaliser again, so its rules hold for them too (SPEC
    # 9.6's avoidance wording, "stay D from X" ...): "without to come near X" ends as "while staying
    # away from X", never as the grammar's plain reading of "coming near"
    again = reread(" ".join(tokens), lex)
    return replace(reading, tokens=again.tokens, speed=min(reading.speed, again.speed),
                   manner=(*reading.manner, *again.manner),
                   ignored=tuple(dict.fromkeys((*reading.ignored, *notes.ignored, *again.ignored))),
                   read_as=tuple(dict.fromkeys((*reading.read_as, *notes.read_as, *again.read_as))))


# --------------------------------------------------------------------------- word classes, once per lexicon

class _Classes:
    """The word classes the rules ask about, computed once per lexicon (the rules run on every
    instruction: a lookup in a set, not a walk over the lexicon's types, keeps them cheap)."""

    def __init__(self, lex: Lexicon):
        self.type_of = {w: t.name for t in lex.types.values() for w in t.words}
        self.type_of.update({p: self.type_of[s] for p, s in lex.plurals().items() if s in self.type_of})
        self.nouns = frozenset(self.type_of) | frozenset(lex.any_type)
        self.verbs = frozenset(w for w in lex.all_words() if "VB" in lex.tags(w)) - self.nouns
        self.describing = frozenset(lex.colors) | frozenset(
            w for w, a in lex.size_adjectives().items() if a.degree == "positive")
        self.starts_object = self.nouns | frozenset(lex.colors) | frozenset(
            w for w in lex.all_words() if {"DT", "PRP$"} & set(lex.tags(w)) or lex.adjective(w) is not None)
        self.units = frozenset(lex.wording().units)
        self.number_phrases = tuple(p for p in lex.wording().numbers if p not in (("a",), ("an",)))
        self.number_first = frozenset(p[0] for p in self.number_phrases)


_CLASSES: dict[str, _Classes] = {}


def _classes(lex: Lexicon) -> _Classes:
    return once_per_lexicon(_CLASSES, lex, _Classes)


# --------------------------------------------------------------------------- the lexicon's table

_TABLES: dict[str, tuple] = {}


def learner_tables(lex: Lexicon) -> tuple[dict[str, tuple[str, str]], tuple[tuple[str, ...], ...]]:
    """({word of a first language: (English reading, language)}, ignored phrases) from the lexicon's
    `learners` section. An English reading "" drops the word (courtesy), reported as ignored."""
    return _tables(lex)[:2]


def _tables(lex: Lexicon) -> tuple:
    """learner_tables, with the first words of the table's and the ignored phrases (a fast check)."""
    return once_per_lexicon(_TABLES, lex, _read_tables)


def _read_tables(lex: Lexicon) -> tuple:
    raw, where = lexicon_section(lex, "learners")
    words: dict[str, tuple[str, str]] = {}
    for language, entries in (raw.get("words") or {}).items():
        if not isinstance(entries, dict):
            raise LexiconError(f"{where}.words.{language}: a mapping of word: English reading expected")
        for typed, read in entries.items():
            words[" ".join(str(typed).lower().split())] = (" ".join(str(read or "").lower().split()), str(language))
    ignored = raw.get("ignored") or []
    if not isinstance(ignored, list):
        raise LexiconError(f"{where}.ignored: a list of phrases expected")
    phrases = longest_first(ignored)
    return (words, phrases, frozenset(k.split()[0] for k in words), frozenset(p[0] for p in phrases),
            max((len(k.split()) for k in words), default=0))


def _first_language(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"the orange Tisch" -> "the orange table"; "por favor" dropped (the table's phrases, longest first)."""
    table, _, firsts, _, longest = _tables(lex)
    if not firsts.intersection(tokens):
        return tokens
    out: list[str] = []
    read_at: set[int] = set()  # positions in `out` of words read from the table
    i = 0
    while i < len(tokens):
        for n in (range(min(longest, len(tokens) - i), 0, -1) if tokens[i] in firsts else ()):
            typed = " ".join(tokens[i:i + n])
            hit = table.get(typed)
            if hit is None or (n == 1 and lex.is_known(typed)):
                continue
            read, _language = hit
            if read:
                read_at.update(range(len(out), len(out) + len(read.split())))
                out += read.split()
                notes.read(tokens[i:i + n], read.split())
            else:
                notes.drop(tokens[i:i + n])
            i += n
            break
        else:
            out.append(tokens[i])
            i += 1
    # the first language's order, a colour after its noun ("mesa negra"): as SPEC 9.4 reads "the table black"
    for k in range(1, len(out)):
        if ({k, k - 1} & read_at and out[k] in lex.colors and _is_noun(out[k - 1], lex)
                and not (k + 1 < len(out) and (_is_noun(out[k + 1], lex) or out[k + 1] in lex.colors))):
            out[k - 1], out[k] = out[k], out[k - 1]
    return out


def _describing(word: str, lex: Lexicon) -> bool:
    return word in _classes(lex).describing


def _adjectives_after_noun(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """Two describing words after the noun ("the box little yellow": SPEC 9.4 reads one) go before it;
    "the big" with no noun after it is "the big one" (the noun of the phrase before it, 8.4)."""
    out = list(tokens)
    for k in range(1, len(out) - 1):
        if _is_noun(out[k - 1], lex) and out[k - 2:k - 1] != ["of"] and _describing(out[k], lex) \
                and _describing(out[k + 1], lex) and not (k + 2 < len(out) and (_is_noun(out[k + 2], lex)
                                                                               or _describing(out[k + 2], lex))):
            typed = out[k - 1:k + 2]
            out[k - 1:k + 2] = [out[k], out[k + 1], out[k - 1]]
            notes.read(typed, out[k - 1:k + 2])
    for k in range(1, len(out)):
        if out[k - 1] == "the" and _describing(out[k], lex) and (k + 1 == len(out) or out[k + 1] in _CLAUSE_BREAK) \
                and any(_is_noun(w, lex) for w in out[:k - 1]):
            notes.read(["the", out[k]], ["the", out[k], "one"])
            out.insert(k + 1, "one")
    return out


_COLOUR_NOUNS = frozenset({"color", "colour"})


def _colour_words(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"the box of color red", "the box of red colour" (Spanish "de color rojo", German "in Rot") ->
    "the red box"; "the red-coloured box", "the red colored box" -> "the red box"."""
    out = list(tokens)
    k = 0
    while k < len(out):
        w = out[k]
        if w == "of" and k > 0 and _is_noun(out[k - 1], lex):
            if out[k + 1:k + 2] and out[k + 1] in _COLOUR_NOUNS and out[k + 2:k + 3] and out[k + 2] in lex.colors:
                colour, n = out[k + 2], 3
            elif out[k + 1:k + 2] and out[k + 1] in lex.colors and out[k + 2:k + 3] and out[k + 2] in _COLOUR_NOUNS:
                colour, n = out[k + 1], 3
            else:
                k += 1
                continue
            typed = out[k - 1:k + n]
            out[k - 1:k + n] = [colour, out[k - 1]]
            notes.read(typed, out[k - 1:k + 1])
            continue
        if w in ("colored", "coloured") and k > 0 and out[k - 1] in lex.colors:
            notes.read(out[k - 1:k + 1], out[k - 1:k])
            del out[k]
            continue
        k += 1
    return out


_PLACE_DEGREES = {"near": ("distance", "min"), "close": ("distance", "min"), "far": ("distance", "max")}


def _more_most(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"the more small box", "the most near cone" (Spanish "más pequeño", French "plus proche") ->
    "the smaller box", "the nearest cone": the lexicon's comparative / superlative of that word."""
    out: list[str] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        if t in ("more", "most") and out and out[-1] in ("the", "a", "an") and i + 2 < len(tokens) \
                and (_is_noun(tokens[i + 2], lex) or tokens[i + 2] in lex.colors):
            adjective = lex.adjective(nxt)
            key = _PLACE_DEGREES.get(nxt) or (
                (adjective.property, adjective.direction) if adjective is not None and adjective.degree == "positive"
                and adjective.kind == "size" else None)
            degree = "comparative" if t == "more" else "superlative"
            word = next((w for w, a in lex.size_adjectives().items()
                         if key and (a.property, a.direction) == key and a.degree == degree), None)
            if word is not None:
                notes.read([t, nxt], [word])
                out.append(word)
                i += 2
                continue
        out.append(t)
        i += 1
    return out


_SUBJECT_AFTER = frozenset({"then", "and", "but", "finally", "first"})


def _subject_you(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"go to the box and then you touch it": "you" after a stage marker and before a verb is the
    request's subject (SPEC 9.4's "you go to X"), dropped; "before / when you ..." keep it."""
    out: list[str] = []
    for i, t in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        if t == "you" and out and out[-1] in _SUBJECT_AFTER and _is_verb(nxt, lex):
            notes.drop(["you"])
            continue
        out.append(t)
    return out


def _infinitive_to(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"without to touch X" (German "ohne zu", Spanish "sin") -> "without touching X"; "and not to
    touch X" -> "and don't touch X"; "turn to see / watch X" -> "turn to face X"."""
    out: list[str] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        after = tokens[i + 2] if i + 2 < len(tokens) else ""
        if t == "without" and nxt == "to" and _is_verb(after, lex) and lex.ing_form(after):
            notes.read([t, nxt, after], [t, lex.ing_form(after)])
            out += [t, lex.ing_form(after)]
            i += 3
            continue
        if t == "not" and nxt == "to" and _is_verb(after, lex) and (not out or out[-1] not in _NEGATED_NOT_AFTER):
            notes.read([t, nxt, after], ["do", "n't", after])
            out += ["do", "n't", after]
            i += 3
            continue
        if t in ("turn", "turns") and nxt == "to" and after in ("see", "watch", "look") and i + 3 < len(tokens):
            skip = 4 if after == "look" and tokens[i + 3] in ("at", "to") else 3
            notes.read(tokens[i:i + skip], ["face"])
            out.append("face")
            i += skip
            continue
        out.append(t)
        i += 1
    return out


def _but_without(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"go to X, but without touching Y": "but" before "without" / "while" adds nothing."""
    out: list[str] = []
    for i, t in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        if t == "but" and nxt in ("without", "while") and out:
            notes.read(["but", nxt], [nxt])
            continue
        out.append(t)
    return out


_POSTURE = frozenset({"stands", "stand", "standing", "lies", "lie", "lying", "sits", "sit", "sitting", "is"})


def _standing_objects(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"the chair that stands / lies / sits near X" (German "steht", "liegt"; Spanish "está"): an
    object's posture says where it is, read "the chair that is near X"."""
    out: list[str] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        if t in ("that", "which") and out and _is_noun(out[-1], lex) and i + 1 < len(tokens):
            j = i + 1
            while j < len(tokens) and tokens[j] in _POSTURE and j < i + 3:
                j += 1
            if j > i + 1 and tokens[i + 1:j] != ["is"] and j < len(tokens) and \
                    (lex.preposition((tokens[j],)) is not None or tokens[j] in ("near", "next", "behind", "in", "on")):
                notes.read(tokens[i:j], [t, "is"])
                out += [t, "is"]
                i = j
                continue
        out.append(t)
        i += 1
    return out


def _is_noun(word: str, lex: Lexicon) -> bool:
    return word in _classes(lex).nouns


# --------------------------------------------------------------------------- distances

def _decimal_comma(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"0,5 m" -> "0.5 m", "1,25m" -> "1.25m": a decimal comma only where a unit follows and one or
    two digits follow the comma (three are a thousands separator as often: refused as before)."""
    units = lex.wording().units
    out = list(tokens)
    for i, t in enumerate(tokens):
        m = _DECIMAL_COMMA.match(t)
        if not m:
            continue
        unit = m.group(3) or (tokens[i + 1] if i + 1 < len(tokens) else "")
        if unit not in units:
            continue
        out[i] = f"{m.group(1)}.{m.group(2)}{m.group(3)}"
        notes.read([t], [out[i]])
    return out


def _is_distance_at(tokens: list[str], i: int, lex: Lexicon) -> int:
    """The number of tokens of a distance ("0.5 m", "0.5m") starting at i, 0 if none."""
    if i < 0 or i >= len(tokens):
        return 0
    c, t = _classes(lex), tokens[i]
    if t[:1].isdigit():
        if _NUMBER.match(t) and i + 1 < len(tokens) and tokens[i + 1] in c.units:
            return 2
        m = _GLUED_DISTANCE.match(t)
        return 1 if m and m.group(2) in c.units else 0
    if t in c.number_first:  # "one metre", "half a metre"
        for phrase in c.number_phrases:
            n = len(phrase)
            if tuple(tokens[i:i + n]) == phrase and i + n < len(tokens) and tokens[i + n] in c.units:
                return n + 1
    return 0


def _distance_words(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"minimum 1 m" -> "at least 1 m" ("maximum": "at most"); "1 m distance" -> "1 m"; the
    lexicon's learners' `ignored` phrases ("all the time") dropped and reported."""
    _, ignored, _, ignored_first, _ = _tables(lex)
    out: list[str] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        hit = next((p for p in ignored if tuple(tokens[i:i + len(p)]) == p), None) if t in ignored_first else None
        if hit is not None and len(tokens) > len(hit):
            notes.drop(hit)
            i += len(hit)
            continue
        if tokens[i:i + 4] == ["at", "a", "distance", "of"] and _is_distance_at(tokens, i + 4, lex):
            notes.read(tokens[i:i + 4], [])  # "at a distance of 0.5 m": the distance (moved to its place below)
            i += 4
            continue
        n = _is_distance_at(tokens, i, lex)
        if n and tokens[i + n:i + n + 3] == ["more", "or", "less"]:  # "1 m more or less": about 1 m
            notes.read(tokens[i:i + n + 3], ["about", *tokens[i:i + n]])
            out += ["about", *tokens[i:i + n]]
            i += n + 3
            continue
        if t in ("minimum", "min", "maximum", "max") and _is_distance_at(tokens, i + 1, lex):
            read = ["at", "least"] if t.startswith("min") else ["at", "most"]
            notes.read([t], read)
            out += read
        elif t == "distance" and out and (_is_distance_at(out, len(out) - 2, lex) == 2
                                          or _is_distance_at(out, len(out) - 1, lex) == 1):
            notes.drop([t])
            d_at = len(out) - (2 if _is_distance_at(out, len(out) - 2, lex) == 2 else 1)
            if d_at > 0 and out[d_at - 1] in _STAY and tokens[i + 1:i + 2] == ["from"]:
                out[d_at:d_at] = ["at", "least"]  # SPEC 9.6: "keep D from X" is at least D, as the normaliser reads it
        else:
            out.append(t)
        i += 1
    return out


def _until(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"until" / "till" for "to": before an object ("until the box", "until it") it is "to"; before a
    distance ("drive until 2 m in front of X") it adds nothing; "back until here" is "back here"."""
    out: list[str] = []
    for i, t in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        if t not in ("until", "till") or not out:
            out.append(t)
        elif _is_distance_at(tokens, i + 1, lex) or nxt == "here":
            notes.drop([t])  # "until 2 m in front of X", "back until here": the place says where
        elif nxt in ("it", "them") or _starts_object(nxt, lex):
            notes.read([t], ["to"])
            out.append("to")
        else:
            out.append(t)  # "wait until you ..." stays as typed
    return out


def _starts_object(word: str, lex: Lexicon) -> bool:
    return word in _classes(lex).starts_object


# --------------------------------------------------------------------------- places

_AT_VERBS = frozenset({"go", "stop", "move", "come", "get", "drive", "approach", "park", "position", "stand", "wait"})


def distance_of(tokens: list[str], lex: Lexicon, notes) -> list[str]:
    """French L1 "à D de X": "go at 1.5 m of the chair", "stop at 50 centimetres of it", "pose the
    block at 10 cm of the cup" -> "go 1.5 m from the chair" (SPEC 8.1's "D from X"). (After the decimal comma.) After "stay" / "keep" it is left as typed: "stay D from X" is
    SPEC 9.6's clearance along the path, which "rester à D de X" (end there) is not."""
    out = list(tokens)
    i = 0
    while i < len(out):
        n = _is_distance_at(out, i, lex)
        if not n or i + n + 1 >= len(out) or out[i + n] != "of" or not _starts_object(out[i + n + 1], lex):
            i += 1
            continue
        a = i - 1 if i > 0 and out[i - 1] == "at" else i
        verb = next((out[k] for k in range(a - 1, max(-1, a - 8), -1) if out[k] in _AT_VERBS or out[k] in
                     ("stay", "keep", "staying", "keeping", "remain", "and", "then")), None)
        if verb not in _AT_VERBS:
            i += 1
            continue
        notes.read(out[a:i + n + 1], [*out[i:i + n], "from"])
        out[a:i + n + 1] = [*out[i:i + n], "from"]
        i = a + n + 1
    return out



def _side_from(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"in front from X", "on the left side from X" -> "... of X"; "behind from X" -> "behind X";
    "X on the left side" with nothing after it -> "X on the left" (8.4's place relative to the robot);
    "in front to X", "behind to X" (Spanish "delante de", "detrás de") likewise; "the side left of X"
    (Spanish and French order) -> "the left side of X"."""
    tokens = list(tokens)
    for i in range(1, len(tokens) - 2):
        if tokens[i] == "side" and tokens[i + 1] in ("left", "right") and tokens[i - 1] == "the" \
                and tokens[i + 2] in ("of", "from", "to"):
            notes.read(tokens[i:i + 2], [tokens[i + 1], "side"])
            tokens[i], tokens[i + 1] = tokens[i + 1], tokens[i]
    out: list[str] = []
    for i, t in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        prev = out[-1] if out else ""
        before = out[-2] if len(out) >= 2 else ""
        if t == "from" and prev in _SIDE_WORDS and (nxt in ("it", "them") or _starts_object(nxt, lex)):
            notes.read([prev, t], [prev, "of"])
            out.append("of")
        elif t == "to" and prev in _SIDE_WORDS and before in ("in", "the", "left", "right") and \
                (nxt in ("it", "them") or _starts_object(nxt, lex)):  # "in front to X" (Spanish "delante de")
            notes.read([prev, t], [prev, "of"])
            out.append("of")
        elif t == "to" and prev == "behind" and (nxt in ("it", "them") or _starts_object(nxt, lex)):
            notes.read([prev, t], [prev])
        elif t == "from" and prev in _FROM_DROPPED and (nxt in ("it", "them") or _starts_object(nxt, lex)):
            notes.read([prev, t], [prev])
        elif t == "side" and len(out) >= 3 and out[-3:-1] == ["on", "the"] and prev in ("left", "right") \
                and nxt not in ("of", "from") and len(out) >= 4 and bool(lex.type_of_noun(out[-4])):
            notes.read(["on", "the", prev, t], ["on", "the", prev])
        else:
            out.append(t)
    return out


def _before_as_front(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"stop before the sink", "go 1 m before the box" (German "vor", French "devant"): right after a
    go verb or a distance, before an object, "before" is a place, "in front of"; elsewhere ("face
    X before going to Y", "go to X before the chair") it keeps its meaning or is refused."""
    out: list[str] = []
    for i, t in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        prev = out[-1] if out else ""
        after_go = _is_verb(prev, lex) and lex.verb_meaning(prev) == "go"
        after_distance = prev in _classes(lex).units
        if t == "before" and (after_go or after_distance) and (nxt in ("it", "them") or _starts_object(nxt, lex)):
            notes.read([t], ["in", "front", "of"])
            out += ["in", "front", "of"]
            continue
        out.append(t)
    return out


def _reflexive_you(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"bring you to X", "put yourself behind X" -> "go ..."; "turn you to X" -> "turn to X"."""
    out: list[str] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        after = tokens[i + 2] if i + 2 < len(tokens) else ""
        if nxt in _REFLEXIVE and (after in _PLACE_AFTER_YOU or _is_distance_at(tokens, i + 2, lex)):
            if t in _PLACE_ONESELF and tokens[i + 2:i + 4] == ["in", "front"]:
                pass  # "put yourself in front of X": a stop there (_make_a_stop)
            elif t in _REFLEXIVE_GO:
                verb = "go" if t in ("bring", "put", "place", "set", "position", "get", "approach") else t
                notes.read([t, nxt], [verb])
                out.append(verb)
                i += 2
                continue
            if t in ("turn", "turns") and after in ("to", "toward", "towards"):
                notes.read([t, nxt], [t])
                out.append(t)
                i += 2
                continue
        out.append(t)
        i += 1
    return out


def _make_a_stop(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"make (there) a stop (there) near X" -> "stop near X"; "..., and stop (there)" at a stage's end
    dropped (the stage ends there); a stop "in front of X" also faces X (docs/language.md)."""
    out: list[str] = []
    stops: list[int] = []  # where a learner's stop starts in `out`
    i = 0
    if not {"make", "do", "stop"}.intersection(tokens) and not _PLACE_ONESELF.intersection(tokens):
        return tokens
    while i < len(tokens):
        t = tokens[i]
        oneself = t in _PLACE_ONESELF and i + 1 < len(tokens) and tokens[i + 1] in _REFLEXIVE \
            and tokens[i + 2:i + 4] == ["in", "front"]
        for form in (("make", "there", "a", "stop"), ("make", "a", "stop", "there"), ("make", "a", "stop"),
                     ("do", "a", "stop"), ("make", "a", "halt"), *([(t, tokens[i + 1])] if oneself else [])):
            if tuple(tokens[i:i + len(form)]) == form:
                notes.read(form, ["stop"])
                stops.append(len(out))
                out.append("stop")
                i += len(form)
                break
        else:
            if t == "and" and i + 1 < len(tokens) and tokens[i + 1] == "stop" and out:
                j = i + 2
                if j < len(tokens) and tokens[j] in _STOP_AFTER:
                    j += 1
                start = max((k + 1 for k in range(len(out)) if out[k] in _CLAUSE_BREAK), default=0)
                passing = passes_without_destination(out[start:])  # "go past X and stop": where is not said
                if (j == len(tokens) or tokens[j] in _CLAUSE_BREAK) and not passing:
                    notes.drop(tokens[i:j])
                    stops.append(-len(out))  # the stop closes the stage that ends here
                    i = j
                    continue
            out.append(t)
            i += 1
    if not stops:
        return out
    return _stops_face(out, stops, notes, lex)


def _stops_face(tokens: list[str], stops: list[int], notes: TokenNotes, lex: Lexicon) -> list[str]:
    """A learner's stop "in front of X" faces X when X's type is fronted (SPEC 9.1: chair, couch,
    sink, fridge; where one stands to use it, facing it): "and face it" after the stage's place.
    Other types keep the place only (the words say no facing)."""
    out = list(tokens)
    for at in sorted(stops, key=abs, reverse=True):
        if at >= 0:
            end = next((k for k in range(at + 1, len(out)) if out[k] in _CLAUSE_BREAK), len(out))
            start = at
        else:
            end = -at
            start = max((k + 1 for k in range(end) if out[k] in _CLAUSE_BREAK), default=0)
        clause = out[start:end]
        if "front" not in clause or any(w in _FACING for w in out):
            continue
        after = clause[clause.index("front") + 1:]
        nouns = [w for w in after if lex.type_of_noun(w)]
        if not nouns and any(w in ("it", "them") for w in after):
            nouns = [w for w in out[:start] if lex.type_of_noun(w)][-1:]  # "it": the object named before
        if nouns and _fronted(lex.type_of_noun(nouns[-1]), lex):
            out[end:end] = ["and", "face", "it"]
            notes.read(["stop"], ["stop", "facing", "it"])
    return out


def _fronted(type_name: str, lex: Lexicon) -> bool:
    entry = (lex.raw.get("types") or {}).get(type_name) or {}
    return bool(entry.get("fronted"))


# --------------------------------------------------------------------------- word order

def _clauses(tokens: list[str]) -> list[tuple[int, int]]:
    """(start, end) of each run of tokens between clause breaks ("and", "then", "but", ...)."""
    spans, start = [], 0
    for k, t in enumerate(tokens):
        if t in _CLAUSE_BREAK:
            if k > start:
                spans.append((start, k))
            start = k + 1
    if start < len(tokens):
        spans.append((start, len(tokens)))
    return spans


def _is_verb(word: str, lex: Lexicon) -> bool:
    return word in _classes(lex).verbs


def _verb_final(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"to the fridge drive", "the red cup on the shelf put", "there the fridge face": the clause's
    last word, a verb, goes first (after "first", "then", "not" ...); a leading "there" is dropped."""
    out = list(tokens)
    for start, end in reversed(_clauses(tokens)):
        lead = start
        while lead < end and out[lead] in _CLAUSE_LEAD:
            lead += 1
        if end - lead < 3 or not _is_verb(out[end - 1], lex) or _is_verb(out[lead], lex):
            continue
        if any(_is_verb(w, lex) for w in out[lead:end - 1] if w not in ("there",)):
            continue  # another verb inside: not a verb-final clause
        body = out[lead:end - 1]
        if body and body[0] == "there":
            notes.drop(["there"])
            body = body[1:]
        verb = out[end - 1]
        notes.read([*out[lead:end]], [verb, *body])
        out[lead:end] = [verb, *body]
    return out


def _verbless_stages(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"first to X, then to Y": a clause after a stage marker that starts with "to" and an object
    and has no verb is "go to" it."""
    if not any(t in ("then", "first", "firstly", "finally") for t in tokens):
        return tokens
    out = list(tokens)
    for start, end in reversed(_clauses(tokens)):
        lead = start
        while lead < end and out[lead] in ("first", "firstly", "then", "finally", "and", "please"):
            lead += 1
        if lead + 1 >= end or out[lead] != "to" or any(_is_verb(w, lex) for w in out[lead:end]):
            continue
        if not (out[lead + 1] in ("it", "them") or _starts_object(out[lead + 1], lex)):
            continue
        notes.read(["to"], ["go", "to"])
        out.insert(lead, "go")
    return out


def _bare_negation(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"(but) not touch X" -> "but don't touch X"; "(don't / not) drive over X" -> "without touching
    X" (the robot never drives over things: the implicit collision constraint, SPEC 9.6's "don't hit
    X"); "(don't / not) pass near X" -> "while staying away from X" (SPEC 9.4's "not coming close")."""
    out: list[str] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        bare = t == "not" and (not out or out[-1] not in _NEGATED_NOT_AFTER)
        neg = 1 if bare else 2 if tokens[i:i + 2] == ["do", "n't"] else 0
        verb = tokens[i + neg] if neg and i + neg < len(tokens) else ""
        after = tokens[i + neg + 1] if neg and i + neg + 1 < len(tokens) else ""
        read, n = None, 0
        if verb in _OVER_VERBS and verb != "pass" and after == "over":
            read, n = ["without", "touching"], neg + 2
        elif verb == "pass" and after == "over":  # passing over X keeps no distance: kept away from it
            read, n = ["while", "staying", "away", "from"], neg + 2
        elif verb == "pass" and after in ("near", "close"):
            n = neg + 2 + (tokens[i + neg + 2:i + neg + 3] in (["to"], ["of"]))
            read = ["while", "staying", "away", "from"]
        if read is not None:
            typed = tokens[i:i + n]
            if out and out[-1] == "but":
                typed = ["but", *typed]
                out.pop()
            notes.read(typed, read)
            out += read
            i += n
            continue
        if bare and _is_verb(verb, lex) and verb != "be":
            notes.read(["not", verb], ["do", "n't", verb])
            out += ["do", "n't"]
            i += 1
            continue
        out.append(t)
        i += 1
    return out


def _trailing_stop_at(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"go to the bottle but don't touch it, stop at 30 cm": a closing "stop / stay at D" gives the
    distance of the one place the instruction goes to ("go 30 cm from the bottle ...")."""
    for k in range(len(tokens) - 3, 0, -1):
        if tokens[k] in ("stop", "stay") and tokens[k + 1] == "at" and _is_distance_at(tokens, k + 2, lex) == \
                len(tokens) - k - 2:
            break
    else:
        return tokens
    distance, head = tokens[k + 2:], tokens[:k]
    places = [j for j in range(1, len(head)) if _is_verb(head[j - 1], lex) and head[j] in ("to", "near")
              and lex.verb_meaning(head[j - 1]) in ("go", "approach")]
    if len(places) != 1 or any(_is_distance_at(head, j, lex) for j in range(len(head))) or \
            any(w in ("then", "first", "firstly", "finally", "after", "afterwards", "next") for w in head):
        # with several stages the stop's place is unclear: left as typed (refused)
        return tokens
    j = places[0]
    out = [*head[:j], *distance, "from", *head[j + 1:]]
    notes.read([*tokens[j - 1:j + 1], "...", *tokens[k:]], [tokens[j - 1], *distance, "from", "..."])
    return out


def _distance_after_place(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """A distance after its place, at the end of a clause: "go near the box 0.3 m" -> "go 0.3 m
    from the box"; "in front of the couch 1 m" -> "1 m in front of the couch"; "stop at D" after
    the place likewise."""
    out = list(tokens)
    for start, end in reversed(_clauses(tokens)):
        n = 0
        for size in (4, 3, 2, 1):
            if end - size > start and _is_distance_at(out, end - size, lex) == size:
                n = size
                break
        if not n:
            continue
        d_at = end - n
        at, distance = d_at, out[d_at:end]
        if out[d_at - 2:d_at] in (["at", "least"], ["at", "most"]) and d_at - 2 > start:
            at, distance = d_at - 2, out[d_at - 2:end]
        elif out[d_at - 1] == "about" and d_at - 1 > start:
            at, distance = d_at - 1, out[d_at - 1:end]
            if out[at - 1] == "at" and at - 1 > start:
                at -= 1  # "at about 1 m"
        elif out[d_at - 1] == "at" and d_at - 1 > start:
            at = d_at - 1  # "stop at 30 cm": the distance alone
        # the clause's place: the first place word after its one verb, its noun phrase ending the clause
        verbs = [j for j in range(start, at) if _is_verb(out[j], lex)]
        ends_np = _is_noun(out[at - 1], lex) or out[at - 1] in ("it", "them") or not lex.is_known(out[at - 1])
        if len(verbs) != 1 or verbs[0] + 1 >= at or not ends_np:  # (an unknown word: a typo of a noun, read later)
            continue
        verb_at = verbs[0]
        place_at = verb_at + 1
        rest = out[place_at:at]
        if any(_is_distance_at(out, j, lex) for j in range(place_at, at)):
            continue
        new = None
        for words, repl in sorted(_PLACES_FROM.items(), key=lambda kv: -len(kv[0])):
            if tuple(rest[:len(words)]) == words:
                new = [*distance, *repl, *rest[len(words):]]
                break
        if new is None and rest[:2] in (["in", "front"],) or rest[:1] in (["behind"],) or \
                rest[:3] in (["to", "the", "left"], ["to", "the", "right"]):
            new = [*distance, *rest]
        elif new is None and rest[:2] in (["on", "the"], ["at", "the"]) and rest[2:4] in (["left", "of"], ["right", "of"]):
            new = [*distance, "to", "the", *rest[2:]]  # French L1 "à gauche de X, à 0,5 m" (s3_french)
        if new is None:
            continue
        notes.read(out[place_at:end], new)
        out[place_at:end] = new
    return out


def _in_a_surface(tokens: list[str], lex: Lexicon, notes: TokenNotes) -> list[str]:
    """"put / leave the cup in the shelf" (Spanish "en", German "in"): a table, a shelf or the floor
    holds nothing inside it, so "in" there can only be "on" (SPEC 9.8). A box stays a container:
    "put it in the box" is refused as before (containers are not modelled)."""
    out = list(tokens)
    for start, end in _clauses(tokens):
        if not any(w in _PUT_VERBS for w in out[start:end]):
            continue
        for k in range(start, end):
            if out[k] not in ("in", "into", "inside") or k == start:
                continue
            j = k + 1
            while j < end and (out[j] in ("the", "a", "an", "your", "that", "this") or out[j] in lex.colors
                               or lex.adjective(out[j]) is not None):
                j += 1
            if j < end and (out[j] == "floor" or lex.type_of_noun(out[j]) in _SURFACE_TYPES):
                notes.read([out[k]], ["on"])
                out[k] = "on"
    return out


# --------------------------------------------------------------------------- run-together words

def compound_readings(word: str, vocabulary: frozenset[str]) -> tuple[str, ...]:
    """"redbox" -> ("red box",), "woodtable" -> ("wood table",): an unknown word read as two known
    words (the lexicon's or the scene's names', each of two letters or more) typed together. The
    front end uses a reading only when it grounds, and reports it as a correction."""
    word = word.lower()
    if not word.isalpha() or len(word) < 5:
        return ()
    out = []
    for k in range(2, len(word) - 1):
        left, right = word[:k], word[k:]
        if left in vocabulary and right in vocabulary:
            out.append(f"{left} {right}")
    return tuple(out)


# The rules in the order they run, and the words without which a rule has nothing to do (a rule
# not listed always runs).
_RULES = (_first_language, _colour_words, _more_most, _adjectives_after_noun, _standing_objects, _subject_you,
          _infinitive_to, _but_without, _decimal_comma, distance_of, _distance_words, _until, _side_from, _before_as_front,
          _reflexive_you, _make_a_stop, _verb_final, _verbless_stages, _bare_negation, _trailing_stop_at,
          _distance_after_place, _in_a_surface)
_TRIGGERS = {
    _colour_words: frozenset({"color", "colour", "colored", "coloured"}),
    _more_most: frozenset({"more", "most"}),
    _standing_objects: frozenset({"that", "which"}),
    _subject_you: frozenset({"you"}),
    _infinitive_to: frozenset({"without", "not", "turn", "turns"}),
    _but_without: frozenset({"but"}),
    _decimal_comma: frozenset(),  # any token with a comma (checked in reword)
    distance_of: frozenset({"of"}),
    _until: frozenset({"until", "till"}),
    _before_as_front: frozenset({"before"}),
    _side_from: frozenset({"from", "side", "to"}),
    _reflexive_you: _REFLEXIVE,
    _bare_negation: frozenset({"not", "n't"}),
    _trailing_stop_at: frozenset({"stop", "stay"}),
    _in_a_surface: frozenset({"in", "into", "inside"}),
}
