"""WordNet synonyms of the lexicon's words, for words the lexicon lacks (issue 21, SPEC 9.5).

Fresh testers keep bringing content words the lexicon lacks ("relocate", "retrieve",
"deposit", "settee", "rear", "adjacent"); a hand list never catches up. The shipped table
drake_dcg/data/synonyms.json says, for each WordNet 3.0 lemma the lexicon does not know, the
lexicon word it means when WordNet makes that clear (benchmarks/build_synonyms.py derives it at
build time from WordNet's senses and tag counts; its docstring gives the rules). At run time
only the table is read, on the first unknown word (start-up and known words never pay for it).

A word in the table is a word of English, so it is no typo (SPEC 9.5 b): its synonyms are its
only readings. The caller (drake_dcg.inference.front_end) grounds each reading like a spelling
correction: it is used only when exactly one distinct answer grounds, and it is reported
("read 'relocate' as 'move' (WordNet synonym)"). A synonym of an intransitive go-verb
("hurry", "step"), or one whose object would be the thing moved where the lexicon word's is a
landmark ("withdraw", "orient"), is a reading only before a place (a preposition or particle)
or "yourself": "circle the table" is not "go the table", which SPEC 9.4's learners' rule reads
as going there, and "withdraw the cup" is not "leave the cup".
"""
from __future__ import annotations

import functools
import json
from typing import NamedTuple

TABLE = "synonyms.json"
FORMAT = "drake_dcg WordNet synonyms"
FORMAT_VERSION = 1
SOURCE_NOTE = "WordNet synonym"
# tags of a word that may start a place after a go-verb ("hurry to", "step behind", "step back to")
PLACE_TAGS = frozenset({"IN", "TO", "RB", "RP"})
ROBOT_OBJECTS = frozenset({"yourself", "your"})  # "orient yourself toward X": the robot is what turns


class Synonym(NamedTuple):
    read: str        # the lexicon word (or form) it is read as
    pos: str         # WordNet's part of speech of the sense
    sense: str       # the WordNet synset, e.g. relocate.v.01
    needs_place: bool


class SynonymTableError(RuntimeError):
    """The shipped table is missing or not this module's format (a broken install)."""


@functools.lru_cache(maxsize=1)
def _table() -> dict[str, tuple[Synonym, ...]]:
    from drake_dcg.resources import data_dir

    path = data_dir() / TABLE
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise SynonymTableError(f"{path}: the WordNet synonym table cannot be read ({e}); rebuild it with "
                                f"python benchmarks/build_synonyms.py") from None
    if raw.get("format") != FORMAT or raw.get("format_version") != FORMAT_VERSION:
        raise SynonymTableError(f"{path}: not a synonym table of format {FORMAT!r} version {FORMAT_VERSION}")
    return {word: tuple(Synonym(e["read"], e["pos"], e["sense"], e.get("needs") == "place") for e in entries)
            for word, entries in raw["words"].items()}


def metadata() -> dict:
    """The table's source, build command and counts (everything but the words)."""
    from drake_dcg.resources import data_dir

    raw = json.loads((data_dir() / TABLE).read_text(encoding="utf-8"))
    raw.pop("words", None)
    return raw


def entries(word: str) -> tuple[Synonym, ...]:
    """The table's entries for `word` (lower-cased), () when it has none."""
    return _table().get(word.lower(), ())


def is_synonym(word: str) -> bool:
    """`word` is in the table: a WordNet word the lexicon has a reading for."""
    return bool(entries(word))


def readings(word: str, following: str | None, lex) -> tuple[str, ...]:
    """The lexicon words `word` may be read as where `following` is the next token (None at the end).

    Only readings the lexicon knows; a go-verb's synonym only before a place word."""
    out: list[str] = []
    for e in entries(word):
        if not all(lex.is_known(w) for w in e.read.split()) and not _manipulation_verb(e.read):
            continue
        if e.needs_place and (following is None or not (PLACE_TAGS & set(lex.tags(following))
                                                        or following in ROBOT_OBJECTS)):
            continue
        if e.read not in out:
            out.append(e.read)
    return tuple(out)


def _manipulation_verb(word: str) -> bool:
    """SPEC 9.8's verbs are read by inference.manipulation_language before the lexicon ("grab")."""
    from drake_dcg.inference import manipulation_language as ml

    return word in (*ml.PICK_VERBS, *ml.PUT_VERBS, *ml.BRING_VERBS)


def note(typed: str, read: str) -> str | None:
    """"WordNet synonym" when `read` is a table reading of `typed` (for the "read 'X' as 'Y'" line)."""
    return SOURCE_NOTE if any(e.read == read for e in entries(typed)) else None
