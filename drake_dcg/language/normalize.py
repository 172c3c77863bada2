"""Token normalisation before parsing: courtesy and framing dropped, numbers with units.

SPEC 8.4: courtesy, greetings and framing ("could you ... please?", "hey robot,", "thanks")
add nothing, so they are dropped here, by the lexicon's `courtesy` lists, before the
grammar sees the words. SPEC 8.1: a distance is a number and a unit; number words ("two
metres", "a metre", "half a metre") and glued units ("50cm", "1.5m") become one numeric
token followed by its unit token. The numbers are checked here (a unit present, the
distance inside [0.05, 20] m) so a bad one exits 2 naming it; what a distance *means*
(within, at least, about) is left to the grounding model (drake_dcg.inference).

Every function takes and returns (position, token) pairs, so the parser's errors still
name the position of a word in the instruction as typed.
"""
from __future__ import annotations

import re

from drake_dcg.language.errors import DistanceError
from drake_dcg.lexicon import Lexicon
from drake_dcg.symbols import DISTANCE_MAX_M, DISTANCE_MIN_M

Pair = tuple[int, str]
# a number as typed: "2", "1.5", ".5" (0.5), "-1" (its sign kept so check_numbers refuses it)
NUMBER = re.compile(r"^-?(?:\d+(?:\.\d+)?|\.\d+)$")
_GLUED = re.compile(r"^(-?(?:\d+(?:\.\d+)?|\.\d+))([^\W\d_]+)$")
# The terminal every number is parsed as (numbers are an open class; the grammar has one word for them).
NUMBER_TERMINAL = "#num"


def is_number(token: str) -> bool:
    return bool(NUMBER.match(token))


def _starts(pairs: list[Pair], i: int, phrase: tuple[str, ...]) -> bool:
    return tuple(t for _, t in pairs[i:i + len(phrase)]) == phrase


_ORDERED: dict[int, tuple] = {}


def _ordered(lex: Lexicon) -> tuple:
    """The courtesy and number phrases longest first, and the first words of each list (once per lexicon)."""
    w = lex.wording()
    key = id(w)
    if key not in _ORDERED:
        if len(_ORDERED) > 16:
            _ORDERED.clear()
        by_len = lambda ps: tuple(sorted(ps, key=len, reverse=True))  # noqa: E731
        _ORDERED[key] = (w, by_len(w.courtesy_leading), by_len(w.courtesy_trailing), by_len(w.courtesy_anywhere),
                         tuple(sorted(w.numbers.items(), key=lambda kv: -len(kv[0]))),
                         frozenset(p[0] for p in w.courtesy_leading), frozenset(p[-1] for p in w.courtesy_trailing),
                         frozenset(p[0] for p in w.courtesy_anywhere), frozenset(p[0] for p in w.numbers))
    return _ORDERED[key][1:]


def drop_courtesy(pairs: list[Pair], lex: Lexicon) -> list[Pair]:
    """Pairs without the lexicon's courtesy phrases (leading ones at the start, repeatedly;
    trailing ones at the end; the rest anywhere). "would you mind going" keeps "go"."""
    w = lex.wording()
    leading, trailing, anywhere, _, lead_first, trail_last, any_first, _ = _ordered(lex)
    out = list(pairs)
    changed = True
    while changed and out:
        changed = False
        for phrase in (leading if out[0][1] in lead_first else ()):
            if len(out) > len(phrase) and _starts(out, 0, phrase):
                after_ing = phrase in w.before_ing
                out = out[len(phrase):]
                if after_ing:
                    base = lex.verb_base(out[0][1])
                    if base and base != out[0][1]:
                        out[0] = (out[0][0], base)
                changed = True
                break
        for phrase in (trailing if out and out[-1][1] in trail_last else ()):
            n = len(phrase)
            if len(out) > n and _starts(out, len(out) - n, phrase):
                out = out[:-n]
                changed = True
                break
    kept: list[Pair] = []
    i = 0
    while i < len(out):
        hit = None if out[i][1] not in any_first else \
            next((p for p in anywhere if _starts(out, i, p) and len(out) > len(p)), None)
        if hit is not None:
            i += len(hit)
            continue
        kept.append(out[i])
        i += 1
    return kept


def read_numbers(pairs: list[Pair], lex: Lexicon) -> list[Pair]:
    """Numbers as one numeric token before their unit: "50cm" -> 50 cm, "two feet" -> 2 feet,
    "half a metre" -> 0.5 metre. A number word not before a unit stays a word."""
    w = lex.wording()
    split: list[Pair] = []
    for pos, tok in pairs:
        m = _GLUED.match(tok)
        if m and m.group(2) in w.units:
            split += [(pos, m.group(1)), (pos, m.group(2))]
        else:
            split.append((pos, tok))
    out: list[Pair] = []
    i = 0
    _, _, _, words, _, _, _, num_first = _ordered(lex)
    while i < len(split):
        for phrase, value in (words if split[i][1] in num_first else ()):
            n = len(phrase)
            if _starts(split, i, phrase) and i + n < len(split) and split[i + n][1] in w.units:
                out.append((split[i][0], f"{value:g}"))
                i += n
                break
        else:
            out.append(split[i])
            i += 1
    return out


def check_numbers(pairs: list[Pair], lex: Lexicon) -> None:
    """SPEC 8.1: every number has a unit and the distance lies in [0.05, 20] m (DistanceError)."""
    units = lex.wording().units
    for k, (pos, tok) in enumerate(pairs):
        if not is_number(tok):
            continue
        unit = pairs[k + 1][1] if k + 1 < len(pairs) else None
        if unit not in units:
            raise DistanceError(tok, pos, "is a number without a unit: say how far, e.g. "
                                          f'"{tok} m", "{tok} cm" or "{tok} ft"')
        metres = float(tok) * units[unit]
        if not DISTANCE_MIN_M <= round(metres, 3) <= DISTANCE_MAX_M:
            raise DistanceError(f"{tok} {unit}", pos, f"is {metres:g} m, outside the distances a goal can "
                                                      f"take ({DISTANCE_MIN_M:g} to {DISTANCE_MAX_M:g} m): "
                                                      f"give a distance in that range")


def normalize(pairs: list[Pair], lex: Lexicon) -> list[Pair]:
    """Courtesy dropped, numbers read and checked (raises DistanceError)."""
    out = read_numbers(drop_courtesy(pairs, lex), lex)
    check_numbers(out, lex)
    return out


def metres(number: str, unit: str, lex: Lexicon) -> float:
    """A number token and its unit word, in metres, rounded to the millimetre."""
    return round(float(number) * lex.wording().units[unit], 3)
