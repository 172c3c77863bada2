"""The grammar's distance phrases (SPEC 8.1): lexical rules from the lexicon, and reading
a parsed distance PP back as (qualifier, metres).

"within 1 m of X", "at least 2.5 meters away from X", "about 1.5 m from X", "2 m or more
from X" are PPs whose tokens hold a qualifier (lexicon `distance_qualifiers`), the number
(tag CD, parsed as the terminal `#num`), its unit (`distance_units`) and the words joining
them to the landmark NP (`distance_prepositions`). Which constraint the distance bounds
is not decided here: the grounding model reads the qualifier class and the number
(drake_dcg.features) and the symbol space offers distance-carrying candidates.
"""
from __future__ import annotations

from dataclasses import dataclass

from drake_dcg.language.normalize import NUMBER_TERMINAL, is_number, metres
from drake_dcg.language.phrase import Phrase
from drake_dcg.language.preterminals import Preterminals
from drake_dcg.lexicon import Lexicon

ABOUT_M = 0.25  # SPEC 8.1: "about D" is D + 0.25 and, when D > 0.3, D - 0.25


def lexical_rules(lex: Lexicon, quote) -> tuple[list[tuple[str, str, float]], dict[str, str]]:
    """Rules for _DQ (qualifier before), _DQA (after: "or more"), _NUM, _UNIT, _DPREP."""
    w = lex.wording()
    pre = Preterminals("td", quote)
    rules = pre.rules

    after = {("or", "more")}
    for words in w.qualifiers:
        lhs = "_DQA" if words in after else "_DQ"
        rules.append((lhs, " ".join(pre(x, "RB") for x in words), 1.0))
    if w.units:
        rules.append(("_NUM", pre(NUMBER_TERMINAL, "CD"), 1.0))
    for unit in w.units:
        rules.append(("_UNIT", pre(unit, "NN"), 1.0))
    for words, tags in w.distance_prepositions.items():
        rules.append(("_DPREP", " ".join(pre(x, t) for x, t in zip(words, tags)), 1.0))
    # "go 1 m to the right of X", "stop 2 m in front of X": a side preposition after the distance
    for prep in lex.prepositions():
        if prep.relation in SIDE_RELATIONS and prep.words[0] != "the":
            rules.append(("_DSIDE", " ".join(pre(x, t) for x, t in zip(prep.words, prep.tags)), 1.0))
    # "get to about 1.5 m from X", "drive over to within 2 m of X": words before the distance
    for phrase, tags in distance_leads(lex).items():
        rules.append(("_DLEAD", " ".join(pre(x, t) for x, t in zip(phrase, tags)), 1.0))
    return rules, pre.tag_of


SIDE_RELATIONS = ("left", "right", "front", "back")


def distance_leads(lex: Lexicon) -> dict[tuple[str, ...], tuple[str, ...]]:
    """The lexicon's `distance_leads` ({phrase: tags}): words a go verb puts before a distance."""
    raw = lex.raw.get("distance_leads") or {}
    if not isinstance(raw, dict):
        return {}
    out = {}
    for phrase, tags in raw.items():
        words, ts = tuple(str(phrase).lower().split()), tuple(str(tags).split())
        if words and len(words) == len(ts):
            out[words] = ts
    return out


@dataclass(frozen=True)
class StatedDistance:
    qualifier: str | None  # at_most | at_least | about | None (no qualifier word)
    metres: float


def stated_distance(pp: Phrase, lex: Lexicon) -> StatedDistance | None:
    """The distance a PP states ("within 1 m of X" -> at_most 1.0), None for a PP without one."""
    words = pp.words
    k = next((i for i, t in enumerate(words) if is_number(t)), None)
    if k is None or k + 1 >= len(words) or words[k + 1] not in lex.wording().units:
        return None
    qual = None
    quals = lex.wording().qualifiers
    for n in (3, 2, 1):
        if k >= n and tuple(words[k - n:k]) in quals:
            qual = quals[tuple(words[k - n:k])]
            break
    if qual is None and tuple(words[k + 2:k + 4]) in quals:
        qual = quals[tuple(words[k + 2:k + 4])]
    return StatedDistance(qual, metres(words[k], words[k + 1], lex))


def candidate_distances(d: float) -> tuple[float, ...]:
    """The bounds a stated distance D can give (SPEC 8.1): D, D + 0.25 and, when D > 0.3, D - 0.25."""
    out = [round(d, 3), round(d + ABOUT_M, 3)]
    if d > 0.3:
        out.append(round(d - ABOUT_M, 3))
    return tuple(x for x in out if 0.05 <= x <= 20.0)
