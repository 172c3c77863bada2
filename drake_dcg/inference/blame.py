"""Refusals that name the real problem, not a word the product would read (SPEC 9.5, 9.8).

The unknown-word check runs on the words the motion grammar reads, so when a sentence fails for
another reason (its manipulation wording is not read, two steps run together) it also names
words that are read once the rest is: a word of a scene name ("wood" of wood_table, SPEC 9.5)
or the floor, a surface (9.8). `blamed(...)` returns the refusal to give instead:

- the unknown-word error without those words, when other unknown words remain (they are what
  to change);
- else the part of the sentence that cannot be read, in the grammar's usual words: the longest
  start of the sentence, as typed, that is an instruction ("please take yellow block" alone
  would be one) and the word that cannot follow it; a "did you mean" with "and" before a verb
  that starts a second step is offered only when it grounds (each suggestion is tried first).
"""
from __future__ import annotations

import re
from contextvars import ContextVar

from drake_dcg.inference.errors import GroundingError
from drake_dcg.language.errors import UnknownWordError, UnparseableError
from drake_dcg.language.scope import CARRYING, MOVING_OBJECTS
from drake_dcg.symbols import FLOOR
from drake_dcg.world import WorldModel

# the words SPEC 9.8's reader takes for the ground as a surface ("put it on the floor")
SURFACE_WORDS = frozenset({FLOOR, "ground"})
# at most this many starts of a sentence are grounded to find the longest that is an instruction
MAX_STARTS = 16
# set while the starts of a sentence are grounded: a refusal inside is only "not an instruction"
_DIAGNOSING: ContextVar[bool] = ContextVar("drake_dcg_diagnosing", default=False)


class NotNamedError(GroundingError):
    """The scene's name words read, but the reading uses no object they name ("the wood chair")."""

    kind = "no-referent"


def readable_words(world: WorldModel, lex) -> frozenset[str]:
    """Words outside the lexicon that are read all the same: the scene's name words and the floor."""
    names = {w for n in world.names for w in re.split(r"[_\W\d]+", n.lower()) if len(w) > 1}
    return frozenset(w for w in names | SURFACE_WORDS if not lex.is_known(w))


def blamed(error: UnknownWordError, instruction: str, world: WorldModel, lex, grounds) -> Exception:
    """The refusal for `instruction` in place of `error` (see the module docstring); `error`
    itself when it names no readable word. `grounds(text)` is True when text is an instruction
    the front end reads (a question counts)."""
    readable = readable_words(world, lex)
    kept = [u for u in error.unknown if u[0] not in readable]
    if len(kept) == len(error.unknown) or _DIAGNOSING.get():
        return error
    # the motion grammar's "picking up ... is not supported" is not so (SPEC 9.8 reads it)
    also = "" if any(f"asks for {what}," in error.also for what in (CARRYING, MOVING_OBJECTS)) else error.also
    if kept:
        kept = _placed(kept, error.instruction)
        return UnknownWordError(*kept[0], error.instruction, tuple(kept[1:]), also=also)
    token = _DIAGNOSING.set(True)
    try:
        return _cannot_follow(instruction, lex, grounds, also, _meanings(error, world))
    finally:
        _DIAGNOSING.reset(token)


def _meanings(error: UnknownWordError, world: WorldModel) -> str:
    """What the read words are: '"wood" names wood_table; "floor" is the floor, a surface to put
    things on'."""
    out = []
    for word in dict.fromkeys(w for w, _, _ in error.unknown):
        if word in SURFACE_WORDS:
            out.append(f'"{word}" is the floor, read as a surface to put things on ("put the cup on the floor")')
        else:
            names = sorted(n for n in world.names if word in re.split(r"[_\W\d]+", n.lower()))
            out.append(f'"{word}" names {" or ".join(names)}')
    return "; ".join(out)


def _placed(unknown, shown: str):
    """The unknown words with their positions in the words the message quotes (a word found
    in a re-read part of the sentence is counted where it stands in the whole)."""
    words = shown.split()
    used: set[int] = set()
    out = []
    for word, pos, suggestion in unknown:
        if not (0 <= pos < len(words) and words[pos] == word) or pos in used:
            pos = next((k for k, w in enumerate(words) if w == word and k not in used), pos)
        used.add(pos)
        out.append((word, pos, suggestion))
    return out


def _cannot_follow(instruction: str, lex, grounds, also: str = "", meanings: str = "") -> UnparseableError:
    """Where the sentence stops being an instruction: the longest start that is one and the word
    after it, quoted as typed (word numbers count the typed words)."""
    typed = instruction.split()
    text = " ".join(typed)
    extra = f"; also, {also}" if also else ""
    for n in range(len(typed) - 1, max(0, len(typed) - 1 - MAX_STARTS), -1):
        start = " ".join(typed[:n])
        if not _word(start) or not grounds(start):
            continue
        word = _word(typed[n]) or typed[n]
        alone = _without_marker(start)
        fix = ""
        if _is_verb(word, lex) and alone == start.rstrip(",;"):
            # a second step run on: "take the block put it on the table" ("and" tried before it is offered)
            joined = f"{alone} and {' '.join(typed[n:])}"
            fix = (f'; did you mean "{joined}"?' if grounds(joined) else
                   '; join two steps with "and" or "then"')
        if not fix and not any(_is_verb(w, lex) for w in typed[:n]):
            fix = '; begin with a verb, e.g. "put the cup on the table" or "go to the table"'
        return UnparseableError(f'"{text}" is not an instruction the robot reads: "{word}" (word {n + 1}) cannot '
                                f'follow "{start.rstrip(",;")}"; "{alone}" alone would be one{fix}{extra}', n, alone)
    return UnparseableError(f'"{text}" is not an instruction the robot reads ({meanings}), and no start of it is '
                            f'one: say it as "go to ...", "pick up ..." or "put ... on ..."{extra}', None, "")


def _is_verb(word: str, lex) -> bool:
    """A verb of the grammar's or of SPEC 9.8's reader ("pick", "take" are no grammar verbs)."""
    from drake_dcg.inference.manipulation_forms import VERBS

    word = _word(word).lower()
    return word in VERBS or "VB" in lex.tags(word)


def _without_marker(start: str) -> str:
    """A start without the step marker it ends with ("..., then" -> "...")."""
    words = start.rstrip(",;").split()
    while len(words) > 1 and _word(words[-1]).lower() in ("and", "then", "next", "after", "afterwards"):
        words.pop()
    return " ".join(words).rstrip(",;")


def _word(text: str) -> str:
    """`text` without its punctuation ("floor," -> "floor")."""
    return re.sub(r"^[^\w']+|[^\w']+$", "", text)
