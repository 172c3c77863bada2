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

The same diagnosis replaces other refusals that do not name what to change (issue 21):
`moving_blamed` the motion grammar's "picking up ... is not supported" (SPEC 9.8 picks up; said
instead: where the sentence stops, why the object cannot be picked up, or what to add);
`verbless_blamed` the grammar's refusal of a placement with no verb ("green can on the wood
table": "put" offered when it grounds); `with_readings` adds to a refusal that quotes the words
as read what was read for what was typed. A word the front end wrote and no one typed is never
blamed as unknown.

Also (refmsg2): `out_of_scope_blamed` replaces the motion grammar's "... is not supported" for
SPEC 9.3's between / through / past / via said in a form 9.3 does not read (the word as typed,
the forms read, what 9.3 gives no meaning, a hedge before the distance) and for "stop" / "wait"
before words that are no place (a hedge: "stop like 50cm ..."; a distance after the place);
`vocative_blamed` names a call to the robot with no comma after it ("Now honey I want you to
...") when the comma changes the reading; an unknown-word refusal names the calls left out
before the words it quotes and, when every unknown word stands before a verb that begins an
instruction, offers that part; a sentence no start of which is read names the one word whose
leaving out makes it one. Every rewording offered is grounded first (SPEC 9.5).
"""
from __future__ import annotations

import difflib
import re
from contextvars import ContextVar

from drake_dcg.inference.errors import GroundingError
from drake_dcg.language.errors import (OutOfScopeError, UnknownWordError, UnparseableError, placed_clause,
                                      shown_position)
from drake_dcg.language.scope import CARRYING, MOVING_OBJECTS
from drake_dcg.symbols import FLOOR, START
from drake_dcg.world import WorldModel

# the words SPEC 9.8's reader takes for the ground as a surface ("put it on the floor")
SURFACE_WORDS = frozenset({FLOOR, "ground"})
# SPEC 9.2's landmark the front end writes for "where you started", "your starting position"
START_WORDS = frozenset({START})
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
    return frozenset(w for w in names | SURFACE_WORDS | START_WORDS if not lex.is_known(w))


def blamed(error: UnknownWordError, instruction: str, world: WorldModel, lex, grounds) -> Exception:
    """The refusal for `instruction` in place of `error` (see the module docstring); `error`
    itself when it names no readable word. `grounds(text)` is True when text is an instruction
    the front end reads (a question counts)."""
    # a word the front end's own rewriting wrote, never typed ("from the counter" read as "off the
    # counter"), is no word for the person to change: blamed like a read word
    readable = readable_words(world, lex) | {u[0] for u in error.unknown if not _typed(u[0], instruction)}
    kept = [u for u in error.unknown if u[0] not in readable]
    if _DIAGNOSING.get():
        return error
    # the motion grammar's "picking up ... is not supported" is not so (SPEC 9.8 reads it)
    also = "" if any(f"asks for {what}," in error.also for what in (CARRYING, MOVING_OBJECTS)) else error.also
    also = also_said(also)  # between / through / past / via: what SPEC 9.3 reads, never "not supported"
    if len(kept) == len(error.unknown):  # no read word blamed: the unknown words, without that claim
        said = error if also == error.also else UnknownWordError(*kept[0], error.instruction, tuple(kept[1:]),
                                                                 also=also)
        return _with_request_part(said, instruction, lex, grounds)
    if kept:
        kept = _placed(kept, error.instruction)
        return _with_request_part(UnknownWordError(*kept[0], error.instruction, tuple(kept[1:]), also=also),
                                  instruction, lex, grounds)
    token = _DIAGNOSING.set(True)
    try:
        return _cannot_follow(instruction, lex, grounds, also, _meanings(error, world), readable)
    finally:
        _DIAGNOSING.reset(token)


def moving_blamed(error: OutOfScopeError, instruction: str, world: WorldModel, lex, grounds, objects) -> Exception:
    """The refusal for `instruction` in place of the motion grammar's "picking up or carrying objects
    (or moving objects) is not supported", which SPEC 9.8 makes untrue: the robot picks up, carries
    and places. Said instead: where the sentence stops being an instruction (its longest start that
    is one and the word after it), else why the object named cannot be picked up (its width, mass,
    height, what rests on it), else what to add ("say where to put it"). `objects(text)` gives the
    objects a reading of `text` uses (None when it is no instruction); `error` itself for another
    out-of-scope phrase."""
    if error.what not in (CARRYING, MOVING_OBJECTS) or _DIAGNOSING.get():
        return error
    token = _DIAGNOSING.set(True)
    try:
        said = _cannot_follow(instruction, lex, grounds, "", "", spare=False)
        if said.position is not None:
            typed = instruction.split()
            k = shown_position(typed, error.phrase.split()[0], error.position)
            if k is not None and k >= said.position:  # "then carry on to ...": the verb read as carrying
                return UnparseableError(f'{said}; "{_word(typed[k])}" (word {k + 1}) is read as moving an object: say '
                                        f'which one to pick up and where to put it (e.g. "pick up the cup and put '
                                        f'it on the table")', said.position, said.prefix)
            return said
        # "move the chair": the object the verb names, read as a place ("go to the chair")
        verb, _, rest = error.phrase.partition(" ")
        named = objects(f"go to {rest}") if rest else None
    finally:
        _DIAGNOSING.reset(token)
    from drake_dcg.scene.graspability import grasp_problems

    if named and len(named) == 1:
        x = next(iter(named))
        problems = grasp_problems(world, x)
        if problems:
            return MovingRefusal("not-graspable", f'"{error.phrase}" (word {error.position + 1}): cannot pick up '
                                 f'{x}: {"; ".join(p.message for p in problems)}', error)
        return MovingRefusal("unparseable", f'"{error.phrase}" (word {error.position + 1}): to move {x}, say where '
                             f'to put it (e.g. "put the {_spoken(x)} on the table", "move the {_spoken(x)} next to '
                             f'the box"); to go to it, "go to the {_spoken(x)}"', error)
    return MovingRefusal("unparseable", f'"{error.phrase}" (word {error.position + 1}): say which one object to pick '
                         f'up and where to put it (e.g. "pick up the cup and put it on the table")', error)


class MovingRefusal(UnparseableError):
    """A request to move an object that SPEC 9.8's reader cannot take, said with its reason
    (`kind`: SPEC 9.7's refusal kind)."""

    def __init__(self, kind: str, message: str, error: OutOfScopeError):
        super().__init__(message, error.position, "")
        self.kind = kind


def _spoken(name: str) -> str:
    """An object's name as said ("yellow_chair" -> "yellow chair")."""
    return re.sub(r"[_\d]+", " ", name).strip()


def _meanings(error: UnknownWordError, world: WorldModel) -> str:
    """What the read words are: '"wood" names wood_table; "floor" is the floor, a surface to put
    things on'."""
    out = []
    for word in dict.fromkeys(w for w, _, _ in error.unknown):
        if word in SURFACE_WORDS:
            out.append(f'"{word}" is the floor, read as a surface to put things on ("put the cup on the floor")')
        elif word in START_WORDS:
            out.append(f'"{word}" is where the robot started ("go back to the start")')
        else:
            names = sorted(n for n in world.names if word in re.split(r"[_\W\d]+", n.lower()))
            if names:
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


def verbless_blamed(error: UnparseableError, instruction: str, world: WorldModel, lex, grounds) -> Exception:
    """The refusal for a sentence with no verb ("green can on the wood table next to the cup",
    "yellow block up on the red box") in place of the grammar's, which quotes the "go to" SPEC 9.4
    puts before a bare object phrase: where the sentence as typed stops being an instruction, and
    "put" offered before it when that reading grounds (tried first), naming the object to move."""
    typed = instruction.split()
    if _DIAGNOSING.get() or not typed or not _verbless(typed, lex, readable_words(world, lex)) \
            or not _head(typed) or not _places_it(typed):
        return error
    token = _DIAGNOSING.set(True)
    try:
        return _cannot_follow(instruction, lex, grounds, known=readable_words(world, lex))
    finally:
        _DIAGNOSING.reset(token)


# at most this many "read X as Y" notes are added to a refusal that quotes the words as read
MAX_READ_NOTES = 4


def with_readings(error: UnparseableError, instruction: str) -> UnparseableError:
    """The grammar's refusal, which quotes the words as read (SPEC 9.4's rewrites, "go to" before
    a bare object phrase), with what was read for what the person typed: 'I read "a metre off" as
    "at least 1 metre from"; I added "go to"', so every word named can be found in what was typed.
    `error` itself when it quotes the words as typed."""
    m = re.match(r'"([^"]+)" is not an instruction the grammar accepts', str(error))
    if not m:
        return error
    typed = [w for w in (_word(w).lower() for w in instruction.split()) if w]
    read = [w for w in (_word(w).lower() for w in m.group(1).split()) if w]
    notes = []
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(a=typed, b=read, autojunk=False).get_opcodes():
        was, now = " ".join(typed[i1:i2]), " ".join(read[j1:j2])
        if op == "replace" and re.sub(r"[\s']", "", was) != re.sub(r"[\s']", "", now).replace("not", "nt"):
            notes.append(f'"{was}" as "{now}"')
        elif op == "insert":
            notes.append(f'"{now}" added')
    if not notes:
        return error
    said = "; ".join(notes[:MAX_READ_NOTES])
    out = UnparseableError(f"{error} (as typed: {said})", error.position, error.prefix, error.nearby)
    return out


# words that end a bare object phrase's head ("green can | on the wood table")
_PLACE_WORDS = frozenset({"on", "onto", "to", "next", "near", "by", "in", "into", "inside", "under", "up", "beside",
                          "behind", "left", "right", "between", "then", "and", "off", "over", "from", "at"})


# words that say where an object is put ("green can on the wood table", "block up on the box")
_PUT_WORDS = frozenset({"on", "onto", "up", "next", "near", "beside", "by", "to", "in", "into", "behind"})


def _head(typed: list[str]) -> str:
    """The object phrase a sentence begins with, without its article ("green can" of "green can on
    the wood table"); "" when it begins with a place word ("BEHIND! back up a metre")."""
    head = []
    for w in typed:
        b = _word(w).lower()
        if b in _PLACE_WORDS or not b:
            break
        head.append(b)
    return " ".join(w for w in head if w not in ("the", "a", "an"))


def _places_it(typed: list[str]) -> bool:
    """Does a place word follow the sentence's first object phrase (it reads as a placement)?"""
    n = len(_head(typed).split())
    return any(_word(w).lower() in _PUT_WORDS for w in typed[n:])


def _put_fix(typed: list[str], lex, grounds, known: frozenset[str]) -> str:
    """For a sentence with no verb that reads as a placement: "put" offered before it when that
    grounds, naming the object to move ("to move the green can, begin with "put": did you mean
    ...?"), else which verbs begin an instruction; "" for any other sentence."""
    if not _verbless(typed, lex, known):
        return ""
    thing = _head(typed)
    if not thing or not _places_it(typed):
        return '; begin with a verb, e.g. "put the cup on the table" or "go to the table"'
    thing = thing
    text = " ".join(typed).rstrip(".!")
    put = f"put {text[0].lower()}{text[1:]}"
    if grounds(put):
        return (f'; a phrase with no verb is read as going to it: to move the {thing}, begin with "put" '
                f'(did you mean "{put}"?)')
    return (f'; begin with a verb: "put the {thing} on ..." to move it, "go to the {thing}" to go there')


def _cannot_follow(instruction: str, lex, grounds, also: str = "", meanings: str = "",
                   known: frozenset[str] = frozenset(), spare: bool = True) -> UnparseableError:
    """Where the sentence stops being an instruction: the longest start that is one and the word
    after it, quoted as typed (word numbers count the typed words); with no such start and `spare`,
    the one word whose leaving out makes it one."""
    typed = instruction.split()
    text = " ".join(typed)
    extra = f"; also, {placed_clause(also, text)}" if also else ""  # numbered as typed too
    put = _put_fix(typed, lex, grounds, known)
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
        if not fix and put:
            fix = put
        elif not fix and _verbless(typed[:n], lex):
            fix = '; begin with a verb, e.g. "put the cup on the table" or "go to the table"'
        return UnparseableError(f'"{text}" is not an instruction the robot reads: "{word}" (word {n + 1}) cannot '
                                f'follow "{start.rstrip(",;")}"; "{alone}" alone would be one{fix}{extra}', n, alone)
    said = f" ({meanings})" if meanings else ""
    spare = _spare_word(typed, lex, grounds, known) if spare else None
    if spare is not None:  # "move the green can from the counter over to the table": "over" stops it
        k, without = spare
        return UnparseableError(f'"{text}" is not an instruction the robot reads{said}: "{_word(typed[k])}" (word '
                                f'{k + 1}) stops it; without it, it is one (did you mean "{without}"?){extra}', k, "")
    return UnparseableError(f'"{text}" is not an instruction the robot reads{said}, and no start of it is '
                            f'one: say it as "go to ...", "pick up ..." or "put ... on ..."{put}{extra}', None, "")


# at most this many words of a sentence are each tried left out, to find the one that stops it
MAX_SPARE_TRIES = 12


def _spare_word(typed: list[str], lex, grounds, known: frozenset[str]) -> tuple[int, str] | None:
    """The one word whose leaving out makes the sentence an instruction, and the sentence without
    it, tried word by word (never a word that names an object, a colour or a number: leaving it out
    would drop part of what was said); None when no such word, or several, do."""
    found = None
    tries = 0
    for k, w in enumerate(typed):
        b = _word(w).lower()
        if not b or b in known or b in lex.colors or lex.type_of_noun(b) is not None or re.search(r"\d", b) \
                or _is_verb(b, lex):  # leaving out the verb changes what is asked ("move the chair")
            continue
        tries += 1
        if tries > MAX_SPARE_TRIES:
            break
        without = " ".join([*typed[:k], *typed[k + 1:]])
        if grounds(without):
            if found is not None:
                return None  # two words would each do: not one thing to change
            found = (k, without)
    return found


def _is_verb(word: str, lex) -> bool:
    """A verb of the grammar's or of SPEC 9.8's reader ("pick", "take" are no grammar verbs)."""
    from drake_dcg.inference.manipulation_forms import VERBS

    word = _word(word).lower()
    return word in VERBS or "VB" in lex.tags(word)


def _typed(word: str, instruction: str) -> bool:
    """Does `word` stand in the instruction as typed (as a whole word; "=" anywhere, "x=0")?"""
    text, w = instruction.lower(), word.lower()
    if not re.search(r"[a-z0-9]", w):
        return w in text
    return re.search(rf"(?<![a-z0-9]){re.escape(w)}(?![a-z0-9])", text) is not None


def _verbless(words, lex, known: frozenset[str] = frozenset()) -> bool:
    """Words with no verb in them: every one a lexicon word (or one of `known`, the scene's name
    words) and none a verb (a word the lexicon lacks that the start was read with, "Retrieve",
    "deposit", is a verb the front end read)."""
    bare = [_word(w).lower() for w in words if _word(w)]
    return all(lex.is_known(w) or w in known for w in bare) and not any(_is_verb(w, lex) for w in bare)


def _without_marker(start: str) -> str:
    """A start without the step marker it ends with ("..., then" -> "...")."""
    words = start.rstrip(",;").split()
    while len(words) > 1 and _word(words[-1]).lower() in ("and", "then", "next", "after", "afterwards"):
        words.pop()
    return " ".join(words).rstrip(",;")


def _word(text: str) -> str:
    """`text` without its punctuation ("floor," -> "floor")."""
    return re.sub(r"^[^\w']+|[^\w']+$", "", text)


# -- out-of-scope phrases that SPEC 9.3 / 8.4 read in other words (refmsg2) ----------------------

# the lexicon rule the motion grammar refuses between / through / past with ("... not supported")
PLACES_RULE = "a place between, along, through, under or over objects"
STOPPING_RULE = "stopping or waiting"
# SPEC 9.3's place words, what each is read in, and the words tried in place of the one typed
PASSING_FORMS = {
    "between": ('"go / stop between X and Y", "drive through between X and Y" or "go through the gap between X and Y"',
                ("between", "go between", "go through the gap between")),
    "through": ('"drive through between X and Y" or "go through the gap between X and Y"',
                ("through the gap between", "go through the gap between", "through between")),
    "past": ('"go past X", "pass left of X" or "go by X on the right"', ("go past", "past", "pass")),
    "via": ('"go to Z via X" (where to go, then the place passed on the way)', ("via",)),
}
PASSING_EXAMPLES = {"between": "stop between the red box and the chair", "through": "drive through the gap between "
                    "the cones", "past": "go past the box on the left", "via": "go to the table via the chair"}
# words after "stop" / "wait" that only hedge what follows ("stop like 50cm from X"): tried as
# "about" and left out (SPEC 8.1's qualifier, or the plain distance)
HEDGES = frozenset({"like", "kinda", "sorta", "roughly", "approximately", "maybe", "say", "basically", "just"})
# words that end the clause a stop belongs to
_CLAUSE_END = frozenset({"and", "then", "but", ",", ";", "."})


def out_of_scope_blamed(error: OutOfScopeError, instruction: str, world: WorldModel, lex, grounds,
                        objects) -> Exception:
    """The refusal for an out-of-scope phrase of the motion grammar that is not so: moving objects
    (`moving_blamed`), SPEC 9.3's between / through / past / via said in a form 9.3 does not read,
    "stop" / "wait" before words that are no place ("stop like 50cm in front of the couch"). Each
    names the word as typed, where it stands, what 9.3 / 8.4 read and a rewording that grounds
    (tried first); `error` itself for any other phrase."""
    if error.what in (CARRYING, MOVING_OBJECTS):
        return moving_blamed(error, instruction, world, lex, grounds, objects)
    if _DIAGNOSING.get():
        return error
    token = _DIAGNOSING.set(True)
    try:
        if error.what == PLACES_RULE and error.phrase.split()[0] in PASSING_FORMS:
            return _passing_blamed(error, instruction, lex, grounds) or error
        if error.what == STOPPING_RULE and error.phrase in ("stop", "wait"):
            return _stop_blamed(error, instruction, lex, grounds) or error
    finally:
        _DIAGNOSING.reset(token)
    return error


def _typed_at(typed: list[str], phrase: str, position: int) -> int | None:
    """Where the word read as `phrase` stands in the words as typed: itself, else the typed word
    spelled most like it ("thru" read as "through")."""
    k = shown_position(typed, phrase, position)
    if k is not None:
        return k
    bare = [_word(w).lower() for w in typed]
    close = difflib.get_close_matches(phrase, bare, n=1, cutoff=0.5)
    return bare.index(close[0]) if close else None


def _first_grounding(candidates, grounds) -> str | None:
    return next((c for c in dict.fromkeys(candidates) if c and grounds(c)), None)


def _passing_blamed(error: OutOfScopeError, instruction: str, lex, grounds) -> UnparseableError | None:
    """'"thru" (word 6), read as "through": "through the cones" is not a form SPEC 9.3 reads; it
    reads "drive through between X and Y" ...; did you mean "..."?' (a rewording offered only when it
    grounds)."""
    typed = instruction.split()
    word = error.phrase.split()[0]
    k = _typed_at(typed, word, error.position)
    if k is None:
        return None
    said = _word(typed[k]) or typed[k]
    read = f', read as "{word}",' if said.lower() != word else ""
    end = next((j for j in range(k + 1, len(typed)) if _word(typed[j]).lower() in _CLAUSE_END
                or typed[j - 1].endswith((",", ";", "."))), len(typed))
    part = _word(" ".join(typed[k:end]))
    forms, instead = PASSING_FORMS[word]
    tried = [" ".join([*typed[:k], w, *typed[k + 1:]]) for w in instead]
    fix = _first_grounding(tried, grounds)
    offer = f'; did you mean "{fix}"?' if fix else ""
    hedge = _hedge_before_number(typed[:k])
    if hedge is not None:  # "go like 2m past the hammer": the hedge is named too
        offer += f'; "{_word(typed[hedge])}" (word {hedge + 1}) hedges the distance after it: leave it out or say "about"'
    # what SPEC 9.3 has no meaning for, said as such: a distance beyond a place passed ("stop 1m past
    # them"), passing through one object ("drive through the box")
    measured = k > 0 and re.search(r"\d", typed[k - 1] + (typed[k - 2] if k > 1 else ""))
    one = word == "through" and not re.search(r"\b(and|both|two|2)\b", part.lower()) \
        and not any(_word(w).lower() in lex.plurals() for w in typed[k + 1:])
    why = ("; it asks for a distance beyond a place passed, which is not supported" if measured else
           "; it asks for passing through one object, which is not supported" if one else "")
    return UnparseableError(f'"{said}" (word {k + 1}){read} is not read in "{part}"{why}: the robot reads "{word}" '
                            f'only as {forms} (e.g. "{PASSING_EXAMPLES[word]}"); say the place in one of those '
                            f'forms{offer}', k, "")


def _hedge_before_number(typed: list[str]) -> int | None:
    """The position of a hedge word standing before a number ("like 2m"), None if none."""
    return next((i for i in range(len(typed) - 1) if _word(typed[i]).lower() in HEDGES
                 and re.match(r"\d", _word(typed[i + 1]))), None)


def also_said(also: str) -> str:
    """An "also, ..." clause without the motion grammar's claim that SPEC 9.3's between / through /
    past / via are not supported: what the robot reads them in instead."""
    m = re.match(r'"(\w+)"( \(word \d+\))? asks for ' + re.escape(PLACES_RULE) + r", which is not supported: .*$",
                 also)
    if not m or m.group(1) not in PASSING_FORMS:
        return also
    return f'"{m.group(1)}"{m.group(2) or ""} is read only as {PASSING_FORMS[m.group(1)][0]}'


def _stop_blamed(error: OutOfScopeError, instruction: str, lex, grounds) -> UnparseableError | None:
    """'"stop" (word 1) is read before a place ("stop at X", "stop 50cm in front of X"), and "like"
    (word 2) is no place: a hedge; did you mean "stop about 50cm in front of the couch"?' The word
    after the stop is named, what it is (a hedge, a place in another order), and a rewording that
    grounds (tried first)."""
    typed = instruction.split()
    k = _typed_at(typed, error.phrase, error.position)
    if k is None or k + 1 >= len(typed):
        return None
    nxt = _word(typed[k + 1]).lower()
    end = next((j for j in range(k + 1, len(typed)) if _word(typed[j]).lower() in _CLAUSE_END), len(typed))
    after = _word(" ".join(typed[k + 1:end]))
    verb = _word(typed[k])
    head = (f'"{verb}" (word {k + 1}) is read before a place ("{verb} at the box", "{verb} 50cm in front of the '
            f'box")')
    if nxt in HEDGES:
        tried = [" ".join([*typed[:k + 1], "about", *typed[k + 2:]]), " ".join([*typed[:k + 1], *typed[k + 2:]])]
        fix = _first_grounding(tried, grounds)
        offer = f'; did you mean "{fix}"?' if fix else '; leave it out or say "about"'
        return UnparseableError(f'{head}, and "{nxt}" (word {k + 2}) is no place: it hedges the distance after it'
                                f'{offer}', k + 1, "")
    # a distance after the place ("stop after them 1 meter"): the distance goes first ("stop 1 meter from them")
    words = [_word(w).lower() for w in typed[k + 1:end]]
    number = next((i for i, w in enumerate(words) if re.fullmatch(r"\d+(\.\d+)?[a-z]*", w)), None)
    fix, order = None, ""
    if number is not None and number > 0:
        n = 2 if number + 1 < len(words) and not re.search(r"[a-z]", words[number]) else 1  # "1 meter" / "1m"
        dist = typed[k + 1 + number:k + 1 + number + n]
        rest = [w for w in typed[k + 1:end] if w not in dist]
        tried = [" ".join([*typed[:k + 1], *dist, "from", *rest[1:], *typed[end:]]),
                 " ".join([*typed[:k + 1], *dist, *rest, *typed[end:]])]
        fix = _first_grounding(tried, grounds)
        d = _word(" ".join(dist))
        order = (f'; "{d}" (word{"s" if n > 1 else ""} {k + 2 + number}{f"-{k + 1 + number + n}" if n > 1 else ""}) '
                 f'goes before the place it measures ("{verb} {d} from the box")')
    offer = (f'; did you mean "{fix}"?' if fix else
             f'; say where to {verb} as a place (e.g. "{verb} next to the box", "{verb} between the cones")')
    return UnparseableError(f'{head}, and "{_word(typed[k + 1])}" (word {k + 2}) does not begin a place the robot '
                            f'reads{order}{offer}', k + 1, "")


# at most this many goal-free words of a sentence are tried with a comma after them
MAX_CALLS = 2


def vocative_blamed(error: Exception, instruction: str, lex, refusal) -> Exception:
    """The refusal for a sentence in which a word that calls the robot ("honey", "sugar": the
    lexicon's goal-free words) stands with no comma after it ("Now honey I want you to go touch
    that green box"): read so, the words after it are taken for a comment, and the refusal names
    a clause, not the call. When the sentence with a comma after the call is refused otherwise, or
    is an instruction, the call is named with that comma offered (tried first) and, if refused,
    what is refused then. `refusal(text)` is the exception text raises, None when it is read;
    `error` itself when no call changes the reading."""
    from drake_dcg.language.word_classes import goal_free_words

    if _DIAGNOSING.get():
        return error
    typed = instruction.split()
    calls = [k for k, w in enumerate(typed[:-1]) if k > 0 and not re.search(r"[,;:.!?]$", w)
             and _word(w).lower() in goal_free_words(lex)][:MAX_CALLS]
    token = _DIAGNOSING.set(True)
    try:
        for k in calls:
            comma = " ".join([*typed[:k], typed[k] + ",", *typed[k + 1:]])
            then = refusal(comma)
            if then is not None and (type(then) is type(error) and str(then) == str(error)):
                continue
            said = _word(typed[k])
            head = (f'"{said}" (word {k + 1}) calls the robot, and with no comma after it the words after it are '
                    f'read as a comment: put a comma after "{said}"')
            if then is None:
                return UnparseableError(f'{head} (did you mean "{comma}"?)', k, "")
            return UnparseableError(f"{head}; read so: {then}", k, "")
    finally:
        _DIAGNOSING.reset(token)
    return error


# at most this many ends of a sentence, each beginning with a verb, are tried as the request itself
MAX_TAILS = 4


class PreambleUnknownWordError(UnknownWordError):
    """Unknown words that all stand before the request ("Well hey there sugar, my grandson set you
    up ..., go on over to that red box"): the unknown-word refusal, with the words left out as calls
    named and the request part offered (it grounds: tried first)."""

    def __init__(self, error: UnknownWordError, note: str):
        super().__init__(*error.unknown[0], error.instruction, tuple(error.unknown[1:]), also=error.also)
        self.args = (f"{self.args[0]}; {note}",)

    def __str__(self) -> str:
        return self.args[0]


def _with_request_part(error: UnknownWordError, instruction: str, lex, grounds) -> UnknownWordError:
    """`error`, saying which words were left out before the words it quotes (calls and greetings:
    "sugar" of "Well hey there sugar, ...") and, when every unknown word stands before a verb that
    begins an instruction the robot reads, that the request begins there (its text offered)."""
    from drake_dcg.language.word_classes import goal_free_words

    typed = instruction.split()
    bare = [_word(w).lower() for w in typed]
    notes = []
    shown = error.instruction.split()
    start = next((k for k in range(len(typed)) if shown and bare[k] == _word(shown[0]).lower()), 0)
    calls = [k for k in range(start) if bare[k] in goal_free_words(lex)]
    if calls:
        named = ", ".join(f'"{_word(typed[k])}"' for k in calls)
        notes.append(f"before the words quoted I left out {named} (word{'s' if len(calls) > 1 else ''} "
                     f"{', '.join(str(k + 1) for k in calls)} as typed) as {'a call' if len(calls) == 1 else 'calls'}"
                     f" to the robot")
    last = max((_typed_place(typed, w, pos) for w, pos, _ in error.unknown), default=-1)
    tails = [k for k in range(last + 1, len(typed)) if _is_verb(bare[k], lex)][:MAX_TAILS]
    token = _DIAGNOSING.set(True)
    try:
        tail_k = next((k for k in tails if grounds(" ".join(typed[k:]))), None)
    finally:
        _DIAGNOSING.reset(token)
    if tail_k is not None:
        notes.append(f'the unknown words all stand before the request, which begins at "{_word(typed[tail_k])}" '
                     f'(word {tail_k + 1} as typed): leave out what comes before it (did you mean '
                     f'"{" ".join(typed[tail_k:])}"?)')
    return PreambleUnknownWordError(error, "; ".join(notes)) if notes else error


def _typed_place(typed: list[str], word: str, pos: int) -> int:
    """Where an unknown word stands in the words as typed (its last place; -1 when not typed)."""
    places = [k for k, w in enumerate(typed) if _word(w).lower() == word.lower()]
    return max(places) if places else len(typed)
