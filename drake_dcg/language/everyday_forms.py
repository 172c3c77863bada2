"""Everyday spoken repairs and afterthoughts, read as the plain phrase they mean.

SPEC 9.4: everyday wording is read as meant where the meaning is clear, and the team adds the forms
fresh probes show (issue 21; the blind12 "distracted parent" set). Each rule is a construction,
never a sentence:

- interruptions: "hang on / hold on" with what may follow it ("kids", "sorry", "a sec", "ok",
  "yeah", "yes") break the request off. At the start they add nothing (ignored); between two noun
  phrases, or before a verb, they are a self-correction like SPEC's "no wait" (below);
- self-corrections with "actually" / "nah": "go to the red box, actually the red chair" -> the
  later noun phrase replaces the one just before the marker ("put the cup, actually the can, on
  the shelf"; "the box, actually the red one" carries the noun into "one"); "face the ball ...
  actually face the couch" -> a marker before a verb replaces the clause it ends. The replaced
  words are listed in `ignored`. "actually" elsewhere stays the hedge SPEC 9.4 ignores;
- afterthought descriptions: "face the counter, the black one" / "stand by the chair the yellow
  one" -> "the black counter" (describing words carried before the noun); "the white chair, the
  one near the black table" -> "the white chair near the black table". Reported as readings. The
  describing words still have to pick the object: "the blue box, the red one" names no box and
  is refused as before;
- clause repairs with the lexicon's self-correction markers: "get the ball no i mean go to the
  ball" -> a marker ("i mean", "no i mean", "no wait", "or rather" ...) before a verb replaces
  the clause it ends (the noun-phrase case is the normaliser's own rule); ignored and said so;
- "once / when / after you have done that" (also "you've finished", "that is done") between two
  requests is "then" (a stage marker, reported): "touch the ball first, and once you have done
  that, face the barrel" -> "touch the ball first, and then face the barrel";
- negated tries: "do not attempt / try to X" -> "do not X" (reported; what "do not X" means is
  decided as before);
Run by language.register_forms.reword (before the regional rules) on the normaliser's working
words, so a typed comma is still seen. A form outside these rules is left as typed and refused as
before (SPEC 9.5).
"""
from __future__ import annotations

from drake_dcg.language.regional_forms import _clause_end, _np_end
from drake_dcg.language.rewrite_log import working_words
from drake_dcg.language.word_classes import is_object_word
from drake_dcg.lexicon import Lexicon

_INTERRUPTIONS = (("hang", "on"), ("hold", "on"))
# what may follow an interruption before the request goes on: address terms, apologies, assent
_AFTER_INTERRUPTION = frozenset({"kids", "guys", "sorry", "ok", "okay", "yeah", "yes", "yep", "right", "um", "uh",
                                 "a", "sec", "second", "one", "moment", "minute"})
_REPAIRS = frozenset({"actually", "nah"})
_DETERMINERS = frozenset({"the", "a", "an", "this", "that", "your"})
_NP_PLACES = frozenset({"near", "by", "next", "beside", "behind", "on", "in", "at", "closest", "nearest",
                        "left", "right"})
_BOUNDARY = frozenset({"and", "then"})


def reword(ws, lex: Lexicon, log) -> None:
    """Apply the rules to the normaliser's working words `ws` (a normalize._Words) in place; `log`
    (a rewrite_log.RewriteLog) takes every reading (typed, read) and every skip (position, text)."""
    if not ws.items:
        return
    _repairs(ws, lex, log)
    _clause_corrections(ws, lex, log)
    _done_that(ws, lex, log)
    _negated_tries(ws, lex, log)
    _afterthoughts(ws, lex, log)


def _marker_at(ws, i: int) -> int:
    """The length of a repair marker at working token i (an interruption with what follows it, or
    "actually" / "nah" with assent after it), or 0."""
    words = working_words(ws)
    n = 0
    if any(ws.at(i, p) for p in _INTERRUPTIONS):
        n = 2
        while i + n < len(words) and words[i + n] in _AFTER_INTERRUPTION and \
                not (words[i + n] in ("a", "one") and (i + n + 1 >= len(words)
                                                       or words[i + n + 1] not in ("sec", "second", "moment", "minute"))):
            n += 1
    if i + n < len(words) and words[i + n] in _REPAIRS:
        n += 1
        while i + n < len(words) and words[i + n] in ("ok", "okay", "yeah", "yes", "no", "sorry"):
            n += 1
    return n


def _np_start(words: list[str], end: int, lex: Lexicon) -> int | None:
    """The start of a noun phrase that ends just before `end` (its determiner), or None."""
    for a in range(end - 1, max(end - 6, -1), -1):
        if words[a] in _DETERMINERS and _np_end(words, a, lex) == end:
            return a
    return None


def _clause_verb_start(ws, end: int, lex: Lexicon) -> int | None:
    """The start of the clause that ends at `end`: the last verb that opens the request, follows
    "and" / "then" or a typed comma, before `end`."""
    words = working_words(ws)
    for k in range(end - 1, -1, -1):
        opens = k == 0 or words[k - 1] in _BOUNDARY or ws.comma_at(k)
        if opens and "VB" in lex.tags(words[k]):
            return k
    return None


def _repairs(ws, lex: Lexicon, log) -> None:
    i = 0
    while i < len(ws.items):
        n = _marker_at(ws, i)
        if not n:
            i += 1
            continue
        words = working_words(ws)
        j = i + n
        if j >= len(words):
            i += 1
            continue
        interruption = words[i] in ("hang", "hold")
        if i == 0 and interruption:
            log.skip(ws.items[0][0], ws.typed(0, j))  # "hang on kids.. ok go stand by the chair"
            del ws.items[0:j]
            continue
        new_end = _np_end(words, j, lex) if words[j] in _DETERMINERS else None
        old_start = _np_start(words, i, lex) if i else None
        if new_end is not None and old_start is not None:
            if words[new_end - 1] == "one" and words[i - 1] != "one":
                ws.replace(new_end - 1, 1, (words[i - 1],))  # "the box, actually the red one"
            log.skip(ws.items[old_start][0], ws.typed(old_start, j))
            del ws.items[old_start:j]
            i = old_start + 1
            continue
        # before a verb: a marker after a whole clause ("face the ball, actually face the couch"),
        # never inside one ("don't actually touch it")
        after_clause = interruption or ws.comma_at(i) or words[i - 1] in ("it", "them") \
            or is_object_word(words[i - 1], lex)
        if "VB" in lex.tags(words[j]) and i > 0 and after_clause:
            start = _clause_verb_start(ws, i, lex)
            if start is not None:
                log.skip(ws.items[start][0], ws.typed(start, j))  # "face the ball hang on ok face the couch"
                del ws.items[start:j]
                i = start + 1
                continue
        i += 1


def _describing(words: list[str], k: int, lex: Lexicon) -> int:
    """The index after the describing words (colours, sizes, name words the lexicon lacks) from k."""
    m = k
    while m < len(words) and m - k < 2 and (words[m] in lex.colors or lex.adjective(words[m]) is not None
                                           or (not lex.is_known(words[m]) and words[m].isalpha())):
        m += 1
    return m


def _afterthoughts(ws, lex: Lexicon, log) -> None:
    i = 1
    while i < len(ws.items):
        words = working_words(ws)
        if words[i] != "the" or words[i - 1] == "one":
            i += 1
            continue
        old_start = _np_start(words, i, lex)
        if old_start is None or words[i - 1] in ("it", "them"):
            i += 1
            continue
        head = i - 1
        m = _describing(words, i + 1, lex)
        if m > i + 1 and m < len(words) and words[m] == "one" and _clause_end(ws, m, lex):
            # "the counter, the black one" -> "the black counter"
            typed = ws.typed(old_start, m + 1)
            desc = tuple(words[i + 1:m])
            src = ws.items[old_start][0]
            ws.items[head:m + 1] = [(src, w) for w in desc] + [(ws.items[head][0], words[head])]
            log.append((typed, " ".join(working_words(ws)[old_start:head + len(desc) + 1])))
            i = head + len(desc) + 1
            continue
        if m == i + 1 and i + 2 < len(words) and words[i + 1] == "one" and words[i + 2] in _NP_PLACES \
                and ws.comma_at(i):
            # "the white chair, the one near the black table" -> "the white chair near the black table"
            log.append((ws.typed(old_start, i + 3), " ".join(words[old_start:i] + [words[i + 2]])))
            del ws.items[i:i + 2]
            continue
        i += 1


_CLAUSE_MARKERS = (("no", "i", "mean"), ("sorry", "i", "mean"), ("i", "mean"), ("i", "meant"), ("no", "wait"),
                   ("wait", "no"), ("or", "rather"))


def _clause_corrections(ws, lex: Lexicon, log) -> None:
    i = 1
    while i < len(ws.items):
        marker = next((p for p in _CLAUSE_MARKERS if ws.at(i, p)), None)
        j = i + len(marker) if marker else 0
        if marker is None or j >= len(ws.items) or "VB" not in lex.tags(ws.items[j][1]):
            i += 1
            continue
        start = _clause_verb_start(ws, i, lex)
        if start is None:
            i += 1
            continue
        log.skip(ws.items[start][0], ws.typed(start, j))
        del ws.items[start:j]
        i = start + 1


_DONE_OPENERS = (("as", "soon", "as"), ("once",), ("when",), ("after",))
_DONE_BODIES = (("you", "have", "done", "that"), ("you", "have", "done", "it"), ("you", "have", "done", "so"),
                ("you", "have", "finished"), ("you", "have", "finished", "that"), ("you", "are", "done"),
                ("that", "is", "done"), ("that", "is", "finished"))


def _done_that(ws, lex: Lexicon, log) -> None:
    i = 1
    while i < len(ws.items):
        opener = next((p for p in _DONE_OPENERS if ws.at(i, p)), None)
        body = opener and next((b for b in sorted(_DONE_BODIES, key=len, reverse=True)
                                if ws.at(i + len(opener), b)), None)
        j = i + len(opener) + len(body) if body else 0
        # a request before it and a verb of the next request after it
        if not body or j >= len(ws.items) or "VB" not in lex.tags(ws.items[j][1]):
            i += 1
            continue
        log.append((ws.typed(i, j), "then"))
        src = ws.items[i][0]
        ws.items[i:j] = [(src, "then")]
        i += 1


_NEGATIONS = (("do", "not"), ("do", "n't"), ("dont",), ("never",))
_TRIES = (("attempt", "to"), ("try", "to"))


def _negated_tries(ws, lex: Lexicon, log) -> None:
    i = 0
    while i < len(ws.items):
        neg = next((p for p in _NEGATIONS if ws.at(i, p)), None)
        if neg is None:
            i += 1
            continue
        k = i + len(neg)
        tried = next((p for p in _TRIES if ws.at(k, p)), None)
        if tried and k + 2 < len(ws.items) and ws.items[k + 2][1].isalpha():
            log.append((ws.typed(i, k + 3), f"{ws.typed(i, k)} {ws.items[k + 2][1]}"))
            del ws.items[k:k + 2]
        i += 1
