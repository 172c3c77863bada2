"""What the wording rules share: the report of their rewrites, their view of the working words, and
their phrase tables read from the lexicon.

SPEC 9.6: no rewrite is silent. The rules of register_forms, regional_forms, everyday_forms,
request_forms and terse_forms rewrite the normaliser's working words (a normalize._Words) in place
and report each change to one RewriteLog: a reading as (typed, read), a dropped phrase as (typed
position, text). learner_forms and place_wording rewrite a token list and keep TokenNotes. One place
for both keeps every rule reporting the same way.

The tables (`front_end.register`, `regional`, `learners`) are data in the lexicon; they are read
once per lexicon (by its digest) because the rules run on every instruction.
"""
from __future__ import annotations

from typing import Callable, TypeVar

from drake_dcg.language.word_classes import by_first
from drake_dcg.lexicon import Lexicon, LexiconError

_T = TypeVar("_T")
_KEPT_LEXICONS = 16  # a cache per table holds this many lexicons (tests build many small ones)


# --------------------------------------------------------------------------- reports

class RewriteLog:
    """Where the rules on working words report: a rewrite to `read_as` as (typed, read), a phrase
    dropped to `ignored` as (typed position, text). `ws`, when given, places `drop`'s tokens."""

    def __init__(self, read_as: list, ignored: list, ws=None):
        self.read_as, self.ignored, self.ws = read_as, ignored, ws

    def append(self, pair: tuple[str, str]) -> None:
        """A reading, as found (a rule reports each rewrite it makes once)."""
        self.read_as.append(pair)

    def read(self, typed: str, read: str) -> None:
        """A reading, unless it changes nothing or was reported already."""
        if typed != read and (typed, read) not in self.read_as:
            self.read_as.append((typed, read))

    def skip(self, pos: int, text: str) -> None:
        """A dropped phrase, at typed position `pos`."""
        self.ignored.append((pos, text))

    def drop(self, i: int, typed: str) -> None:
        """A dropped phrase, at working token i of `ws`."""
        self.ignored.append((self.ws.items[i][0], typed))


class TokenNotes:
    """What rules on a token list changed: (typed, read) pairs and dropped phrases, in the order
    found. `empty_read_drops`: a reading to no words is a dropped phrase (else a reading to "")."""

    def __init__(self, *, empty_read_drops: bool = True):
        self.read_as: list[tuple[str, str]] = []
        self.ignored: list[str] = []
        self._empty_read_drops = empty_read_drops

    def read(self, typed, read) -> None:
        typed, read = " ".join(typed), " ".join(read)
        if not read and self._empty_read_drops:
            self.drop(typed.split())
        elif typed != read and (typed, read) not in self.read_as:
            self.read_as.append((typed, read))

    def drop(self, typed) -> None:
        self.ignored.append(" ".join(typed))


# --------------------------------------------------------------------------- the working words

def working_words(ws) -> list[str]:
    """The working words of `ws`, without their typed positions."""
    return [w for _, w in ws.items]


def typed_gap_after(ws, i: int) -> str:
    """The typed characters between working token i and the next typed token ("" for an inserted one)."""
    src = ws.items[i][0]
    if src < 0:
        return ""
    end = ws.spans[src][1]
    nxt = ws.spans[src + 1][0] if src + 1 < len(ws.spans) else len(ws.instruction)
    return ws.instruction[end:nxt]


def report(ws, i: int, j: int, repl: tuple[str, ...], log: RewriteLog) -> None:
    """Working tokens i..j-1 replaced by `repl` and reported (as ignored when nothing replaces them);
    the new words keep the typed span of the old ones, so a later rule's report quotes it whole."""
    if repl:
        log.append((ws.typed(i, j), " ".join(repl)))
        first, last = ws.items[i][0], ws.items[j - 1][0]
        ws.items[i:j] = [(last if k == len(repl) - 1 and k else first, w) for k, w in enumerate(repl)]
    else:
        _report_dropped(ws, i, j, log)


def report_at_first(ws, i: int, j: int, repl: tuple[str, ...], log: RewriteLog) -> None:
    """As `report`, but every new word takes the typed position of the first old one."""
    if repl:
        log.append((ws.typed(i, j), " ".join(repl)))
        ws.replace(i, j - i, repl)
    else:
        _report_dropped(ws, i, j, log)


def _report_dropped(ws, i: int, j: int, log: RewriteLog) -> None:
    log.skip(ws.items[i][0], ws.typed(i, j))
    del ws.items[i:j]


def rewrite_phrases(ws, rewrites, log: RewriteLog, replace=report) -> None:
    """Each (phrase, words) of `rewrites` (longest first) replaced where it stands, left to right,
    by `replace` (report or report_at_first), which reports it."""
    index = by_first(rewrites)
    i = 0
    while i < len(ws.items):
        for typed, repl in index.get(ws.items[i][1], ()):
            if ws.at(i, typed):
                replace(ws, i, i + len(typed), repl, log)
                i += max(len(repl), 1) - 1
                break
        i += 1


def drop_phrases(ws, phrases, log: RewriteLog) -> None:
    """Each phrase of `phrases` (longest first) dropped where it stands and reported as ignored,
    unless it is the whole instruction."""
    index = by_first(phrases)
    i = 0
    while i < len(ws.items):
        hit = next((p for p in index.get(ws.items[i][1], ()) if ws.at(i, p)), None)
        if hit is None or len(hit) >= len(ws.items):
            i += 1
            continue
        _report_dropped(ws, i, i + len(hit), log)


# --------------------------------------------------------------------------- the lexicon's tables

def once_per_lexicon(cache: dict[str, _T], lex: Lexicon, build: Callable[[Lexicon], _T]) -> _T:
    """build(lex), kept in `cache` by the lexicon's digest."""
    key = lex.digest()
    got = cache.get(key)
    if got is None:
        got = build(lex)
        if len(cache) > _KEPT_LEXICONS:
            cache.clear()
        cache[key] = got
    return got


def lexicon_section(lex: Lexicon, *path: str) -> tuple[dict, str]:
    """The lexicon's section at `path` ({} when absent) and where it is ("<sources>: a.b", for
    errors); a LexiconError unless it is a mapping."""
    raw = lex.raw
    for key in path:
        raw = raw.get(key) or {}
    where = f"{', '.join(lex.sources)}: {'.'.join(path)}"
    if not isinstance(raw, dict):
        raise LexiconError(f"{where}: a mapping expected")
    return raw, where


def phrase_tables(lex: Lexicon, *path: str, lists: tuple[str, ...]) -> tuple[tuple, dict[str, tuple]]:
    """The section at `path`: its `rewrites` (phrase -> words) as (phrase, words) pairs and each list
    of `lists` as phrases, longest phrase first, blank phrases left out."""
    raw, where = lexicon_section(lex, *path)
    rewrites = raw.get("rewrites") or {}
    tables = {name: raw.get(name) or [] for name in lists}
    if not isinstance(rewrites, dict) or not all(isinstance(t, list) for t in tables.values()):
        names = " and ".join((", ".join(lists[:-1]), lists[-1])) if len(lists) > 1 else lists[0]
        raise LexiconError(f"{where}: rewrites (a mapping), {names} (lists of phrases) expected")
    pairs = tuple(sorted(((phrase(k), phrase(v)) for k, v in rewrites.items() if str(k).strip()),
                         key=lambda kv: -len(kv[0])))
    return pairs, {name: longest_first(t) for name, t in tables.items()}


def phrase(text) -> tuple[str, ...]:
    """A table entry as the working words it matches (lower case, split at white space)."""
    return tuple(str(text).lower().split())


def longest_first(entries) -> tuple[tuple[str, ...], ...]:
    """The distinct phrases of `entries` (blank ones left out), longest first."""
    return tuple(sorted({phrase(p) for p in entries if str(p).strip()}, key=len, reverse=True))
