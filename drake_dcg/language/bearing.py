"""Describing phrases measured from the robot or against a landmark (SPEC 8.4).

"the box on your right", "the chair in front of you": a PP with no NP whose words are one
entry of the lexicon's `bearings` (a sector of the object's bearing from the robot);
"the box nearest the table", "the box farthest from the sink": a PP whose head is one
entry of `landmark_superlatives` (min or max of the distance to the landmark's footprint).
This module gives the grammar their lexical rules and reads them back from a parsed PP;
which object they pick is computed by the features (drake_dcg.features) and learnt by the
model like every other describing phrase.
"""
from __future__ import annotations

from drake_dcg.language.phrase import Phrase
from drake_dcg.language.preterminals import Preterminals
from drake_dcg.lexicon import Lexicon

SECTORS = ("front", "back", "left", "right")


def _section(lex: Lexicon, name: str) -> dict[tuple[str, ...], str]:
    raw = lex.raw.get(name) or {}
    return {tuple(str(k).lower().split()): str(v) for k, v in raw.items()} if isinstance(raw, dict) else {}


def bearings(lex: Lexicon) -> dict[tuple[str, ...], str]:
    return {k: v for k, v in _section(lex, "bearings").items() if v in SECTORS}


def landmark_superlatives(lex: Lexicon) -> dict[tuple[str, ...], str]:
    return {k: v for k, v in _section(lex, "landmark_superlatives").items() if v in ("min", "max")}


def lexical_rules(lex: Lexicon, quote) -> tuple[list[tuple[str, str, float]], dict[str, str]]:
    """_BEARING (a whole robot-relative place) and _LMSUP (a landmark superlative head)."""
    make = Preterminals("tb", quote)
    rules = make.rules

    def pre(word: str) -> str:
        return make(word, tag_for(word))

    for words in bearings(lex):
        rules.append(("_BEARING", " ".join(pre(x) for x in words), 1.0))
    # introducing sentences (lexicon `introducers`, `intro_places`: phrase -> one tag per word)
    for section, lhs in (("introducers", "_INTRO"), ("intro_places", "_THERE")):
        for phrase, tags in (lex.raw.get(section) or {}).items():
            words = str(phrase).lower().split()
            tags = str(tags).split()
            rules.append((lhs, " ".join(make(x, str(t)) for x, t in zip(words, tags)), 1.0))
    for words in landmark_superlatives(lex):
        rules.append(("_LMSUP", " ".join(pre(x) for x in words), 1.0))
    for word in position_adjectives(lex):  # "the left white chair"
        rules.append(("_POSADJ", make(word, "JJ"), 1.0))
    return rules, make.tag_of


def position_adjectives(lex: Lexicon) -> dict[str, tuple[str, ...]]:
    """{describing word: its bearing phrase} ("left" -> "on the left"), only phrases of `bearings`."""
    raw = lex.raw.get("position_adjectives") or {}
    known = bearings(lex)
    out = {}
    for word, phrase in (raw.items() if isinstance(raw, dict) else ()):
        words = tuple(str(phrase).lower().split())
        if words in known:
            out[str(word).lower()] = words
    return out


def tag_for(word: str) -> str:
    """The Penn tag a word of these phrases carries in the parse (the corpus writes the same)."""
    if word.endswith("est"):
        return "JJS"
    if word.endswith("er"):
        return "JJR"
    return {"you": "PRP", "your": "PRP$", "the": "DT", "to": "TO", "ahead": "RB", "robot": "NN"}.get(
        word, "IN" if word in ("on", "in", "of", "behind", "from") else "NN")


def bearing_of(pp: Phrase, lex: Lexicon) -> str | None:
    """The sector a PP names ("on your right" -> right), None if it is not a bearing phrase."""
    if pp.children:
        return None
    return bearings(lex).get(tuple(pp.words))


def superlative_of(pp: Phrase, lex: Lexicon) -> str | None:
    """'min' / 'max' for a landmark-superlative PP ("nearest the table"), None otherwise."""
    sup = landmark_superlatives(lex)
    words = tuple(t.word for t in pp.tokens)
    return sup.get(words)
