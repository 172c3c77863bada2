"""Small questions about words the normaliser and its rule modules share (one place, no cycle).

language.normalize runs language.register_forms inside its reading of a request; both ask
whether a word names an object, whether it carries no goal, and look phrases up by their first
word. These answers live here, below both, so neither imports the other back.
"""
from __future__ import annotations

import re
import unicodedata

from drake_dcg.lexicon import Lexicon, LexiconError

_GOAL_FREE: dict[str, frozenset[str]] = {}
_NO_WORD = re.compile(r"^[^\w]+$")
_EMOJI_CATEGORIES = frozenset({"So", "Sk", "Mn", "Me", "Cf"})  # symbols, their modifiers, joiners


def is_object_word(word: str, lex: Lexicon) -> bool:
    """A noun of an object type, a word for any type, a plural, or "one"."""
    return bool(lex.type_of_noun(word)) or word in lex.any_type or word in lex.plurals() or \
        word in lex.function_words("one_nouns")


def goal_free_words(lex: Lexicon) -> frozenset[str]:
    """Words that carry no goal ("um", "yo", "ngl", "lol"; the lexicon's front_end.goal_free): the
    parser may skip each at a cost inside its chart, and the front end reports every one skipped
    (SPEC 9.4: said so, never silent)."""
    key = lex.digest()
    got = _GOAL_FREE.get(key)
    if got is None:
        raw = (lex.raw.get("front_end") or {}).get("goal_free") or []
        if not isinstance(raw, list):
            raise LexiconError(f"{', '.join(lex.sources)}: front_end.goal_free: a list of phrases expected")
        got = _GOAL_FREE[key] = frozenset(w for p in raw for w in str(p).lower().split())
    return got


def is_goal_free(token: str, lex: Lexicon) -> bool:
    """A goal-free word of the lexicon, or a token of pictographs only (an emoji: "😭"); never an
    undecodable byte (a surrogate) or other unknown characters, which stay errors."""
    if token in goal_free_words(lex):
        return True
    if not _NO_WORD.match(token):
        return False
    return all(unicodedata.category(ch) in _EMOJI_CATEGORIES for ch in token)


_BY_FIRST: dict[int, tuple] = {}


def by_first(table) -> dict:
    """`table`'s entries by their first word (once per table: tables live as long as their rules)."""
    got = _BY_FIRST.get(id(table))
    if got is None or got[0] is not table:
        index: dict = {}
        for entry in table:
            phrase = entry[0] if isinstance(entry[0], tuple) else entry
            index.setdefault(phrase[0], []).append(entry)
        if len(_BY_FIRST) > 256:
            _BY_FIRST.clear()
        got = _BY_FIRST[id(table)] = (table, index)
    return got[1]


# SPEC 9.3: words of a place passed on the way (window once). A closing "and stop there" after one
# does not say where the robot stops, so the rules that drop such a stop leave it to the parser.
PASSING_WORDS = frozenset({"past", "via", "passing", "through", "thru"})


def passes_without_destination(clause: list[str]) -> bool:
    """ "go past X", "drive through the gap": a place passed on the way and no destination ("to Z")."""
    return bool(PASSING_WORDS.intersection(clause)) and not {"to", "toward", "towards", "at"}.intersection(clause)


# A distance as typed (shared by the normaliser and the wording modules, which import each other's
# callers: here so that none imports another for it)
_WHOLE_NUMBER = re.compile(r"^\d+(?:\.\d+)?$")
_GLUED_DISTANCE = re.compile(r"^\d+(?:\.\d+)?[^\W\d_]+$")


def distance_end(words: list[str], i: int, units) -> int | None:
    """The index after a distance starting at i ("0.5 m", "50cm", "a metre", "two feet", "a couple of
    metres", "half a metre"), or None."""
    if i >= len(words):
        return None
    w = words[i]
    if _GLUED_DISTANCE.match(w) and re.sub(r"^\d+(?:\.\d+)?", "", w) in units:
        return i + 1
    for k in range(i + 1, min(i + 5, len(words))):
        if words[k] in units:
            lead = words[i:k]
            if (len(lead) == 1 and (_WHOLE_NUMBER.match(lead[0]) or lead[0] in _DISTANCE_NUMBER_WORDS)) or \
                    lead in (["a"], ["an"], ["half", "a"], ["half", "an"], ["a", "couple", "of"], ["couple", "of"]):
                return k + 1
            return None
    return None


_DISTANCE_NUMBER_WORDS = frozenset({"one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "a", "an"})


_MEANINGS: dict[tuple[str, str], str | None] = {}


def verb_meaning(lex: Lexicon, word: str) -> str | None:
    """The section 3 meaning of a verb form ("touching" -> touch), None for other words (memoised)."""
    key = (lex.digest(), word)
    if key not in _MEANINGS:
        if len(_MEANINGS) > 4096:
            _MEANINGS.clear()
        _MEANINGS[key] = lex.verb_meaning_in(lex.verb_base(word) or word, ()) if "VB" in lex.tags(word) or \
            lex.verb_base(word) else None
    return _MEANINGS[key]
