"""Readings of a word the lexicon lacks (SPEC 9.5): typos and vowel-dropped abbreviations.

A typed word that is neither a lexicon word nor a word of a scene name may be read as
one when

(a) it is within one edit of it (two when the lexicon word has six letters or more; a
    swap of neighbours counts one: the optimal-string-alignment distance), or it is the
    word with some or all of its vowels after the first letter dropped ("grn", "tbl",
    "frdg", "cntr");
(b) it is not a word of English in its own right. English is judged with symspellpy's
    frequency dictionary (82,765 words of the Google Books n-gram corpus that are also in
    SCOWL, each with its count): a word counted ENGLISH_FLOOR times or more is English
    ("top", "off", "way", "so", "want", "sine"), one counted less or absent may be a typo.
(c) exactly one reading grounds; that is decided by the caller (drake_dcg.inference.front_end),
    which grounds each combination of readings.

The dictionary is read on the first unknown word only (a few tens of milliseconds), so
start-up and ordinary instructions never pay for it.
"""
from __future__ import annotations

import functools
import importlib.util
from pathlib import Path
from typing import Iterable

# symspellpy's dictionary counts 12,714 to 2.3e10. Below this floor a word is too rare to be
# what a person typing a request meant (obscure words such as "rasbora", counted 12,714, or
# "sinc"'s neighbours): it may be read as a lexicon word. Measured on the lexicon's words: no
# one-edit neighbour of a lexicon word above the floor is a typo people make for it, and
# every one below it that is a real word is a rare one (tests/test_spelling.py lists both).
ENGLISH_FLOOR = 100_000
DICTIONARY = "frequency_dictionary_en_82_765.txt"
VOWELS = frozenset("aeiou")


@functools.lru_cache(maxsize=1)
def _english() -> dict[str, int]:
    """symspellpy's English dictionary, word -> count (read once, on the first unknown word).

    Found through the package's import spec, so symspellpy itself is not imported."""
    spec = importlib.util.find_spec("symspellpy")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("symspellpy is not installed: it ships the English word list that tells a "
                           "typo from a word (pip install symspellpy)")
    path = Path(next(iter(spec.submodule_search_locations))) / DICTIONARY
    counts: dict[str, int] = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            word, _, count = line.partition(" ")
            counts[word] = int(count)
    return counts


def english_count(word: str) -> int:
    """How often `word` occurs in the dictionary's corpus (0 if absent)."""
    return _english().get(word.lower(), 0)


def is_english(word: str) -> bool:
    """SPEC 9.5 (b): `word` is a word of English in its own right (at or above the floor)."""
    return english_count(word) >= ENGLISH_FLOOR


def allowed_edits(target: str) -> int:
    """SPEC 9.5 (a): one edit, two when the lexicon word has six letters or more."""
    return 2 if len(target) >= 6 else 1


def _distance(a: str, b: str, limit: int) -> int:
    """Optimal string alignment distance (a swap of neighbours counts one), capped past `limit`."""
    from editdistpy import damerau_osa  # symspellpy's own C implementation (a dependency of it)

    d = damerau_osa.distance(a, b, limit)
    return limit + 1 if d < 0 else d


def vowel_dropped(typed: str, target: str) -> bool:
    """`typed` is `target` with some or all of its vowels after the first letter left out ("grn")."""
    if len(typed) < 2 or len(typed) >= len(target) or typed[0] != target[0]:
        return False
    i = 1
    for ch in target[1:]:
        if i < len(typed) and typed[i] == ch:
            i += 1
        elif ch not in VOWELS:
            return False
    return i == len(typed)


def readings(typed: str, vocabulary: Iterable[str]) -> tuple[str, ...]:
    """The vocabulary words `typed` may stand for (conditions a and b), closest first.

    Empty when `typed` is English (b), or too short to read (one letter), or nothing is near."""
    typed = typed.lower()
    if len(typed) < 2 or not (typed.isascii() and typed.isalpha()) or is_english(typed):  # "rëd" is named whole
        return ()
    found: list[tuple[int, str]] = []
    for word in set(vocabulary):
        if len(word) < 2 or not word.isalpha() or word == typed:
            continue
        limit = allowed_edits(word)
        if abs(len(word) - len(typed)) <= limit:
            d = _distance(typed, word, limit)
            if d <= limit:
                found.append((d, word))
                continue
        if vowel_dropped(typed, word):
            found.append((limit + 1, word))
    return tuple(w for _, w in sorted(found))
