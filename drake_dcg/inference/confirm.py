"""Asking to confirm a reading that leaves out what blocks the instruction (SPEC 9.5, 9.7).

A refusal only because of words the lexicon lacks (UnknownWordError) or an order of words the
grammar does not take (UnparseableError) turns into a question when the instruction, with the
fewest goal-free words left out, is read: "I do not know 'fixin', 'sweep'. Did you mean 1:
'put the cup on the shelf' (leaving out 'i am fixin to sweep so')?" (the team's reading of
SPEC 9.5's "a suggestion ... tried before it is printed", asked as 9.7 asks; docs/semantics.md
"confirm"). It is a question, never an answer: exit 2 until `--answer 1` (or "yes" when there is
one option, or words of an option) picks it.

The readings tried, fewest words left out first:

- the unknown words alone;
- the unknown words with whole segments of the sentence around them: a segment ends at , ; : . !
  ?, and starts at a clause word (and, but, so, then, because, where, ...) or at a verb that runs
  on after another word ("for me put that ...");
- for an unparseable sentence (no unknown word), whole segments alone.

A reading is offered only when

- nothing it leaves out names an object of the scene, a place or a distance, or says what not to
  do: a type noun ("shelf", "one", "thing"), a colour, a word of a scene name, `start`, the floor
  as a place ("on the floor"), a number, unit or amount, a pronoun ("it", "their", "there"), a
  negation, a restriction ("only"), a number of times ("x2"), an unknown particle of a verb
  ("back off") or relation word ("parallel to it"), an unknown word that heads a noun phrase ("the
  credenza", "the table lamp": it may name an object) or stands before an object phrase it is not
  inside ("then blorp the red cup": its verb) or before a pronoun ("circle it");
- nothing it leaves out says where or how the robot ends up, or what it does: a side or place word
  (left, right, front, back, behind, away, beside, between, past, through, around, near, far), an
  orientation ("facing"), a keep-away ("stay", "keep", "avoid"), a verb the lexicon knows, an
  unknown word next to one of these ("diagonally behind": another region, SPEC 9.1; "on your left
  flibber"), or an unknown word that is the verb of a clause of its own ("and reverse");
- it does not leave out the first word without keeping a verb ("gehe zur roten Kiste" would be
  read as "go to" the rest), and the sentence's words did not simply run out ("go to X and");
- what it keeps grounds through the whole front end (SPEC 9.6's nothing-dropped check included)
  to a set without a conflict and without a question of its own.

The readings of the fewest words left out are the options (same sets: one option; at most
MAX_OPTIONS). The search is bounded (MAX_TRIES groundings, BUDGET_S seconds): it runs only on
the refusal path. No reading: the refusal stands as it was.
"""
from __future__ import annotations

import itertools
import re
import time
from dataclasses import replace
from typing import Callable

from drake_dcg.inference.questions import MAX_OPTIONS, Option, Question
from drake_dcg.inference.result import Grounding
from drake_dcg.language.errors import UnknownWordError, UnparseableError
from drake_dcg.symbols import START

MAX_TRIES = 12       # readings grounded at most (each is one whole grounding, ~0.1-0.4 s)
BUDGET_S = 1.5       # and for at most this long
MAX_REREADS = 2      # times the search starts again with words a reading showed to be unknown
MAX_SEGMENTS = 3     # segments left out together at most
# words that start a clause: a segment begins with one
CLAUSE_WORDS = frozenset({"and", "but", "so", "then", "or", "because", "cause", "cuz", "coz", "since", "where",
                          "while", "though", "although", "plus", "if", "as", "cos"})
# words after which a verb does not start a new clause ("to go", "please put", "you go", "don't hit")
_BEFORE_A_VERB = frozenset({"to", "please", "pls", "plz", "you", "u", "i", "we", "can", "could", "would", "will",
                            "must", "should", "not", "don't", "dont", "do", "let's", "lets", "and", "then", "or",
                            "but", "so", "kindly", "just", "now", "also", "first", "next", "finally", "without",
                            "and", "n't", "never", "go", "come", "'ll", "gonna", "wanna", "need", "want", "like"})
# determiners the lexicon's `determiners` section (the, a, that, your, its, any, ...) does not list, which
# still start or stand inside a noun phrase here
_MORE_DETERMINERS = frozenset({"these", "those", "my", "our", "their", "his", "her", "some", "each", "every"})
_PLACE_PREPOSITIONS = frozenset({"on", "onto", "to", "into", "at", "near", "by", "off", "from", "in", "under",
                                 "over", "toward", "towards", "beside", "behind", "past", "via", "through"})
# words that refer to an object or place of the scene (SPEC 9.4: a pronoun in a comment names its object)
_REFERRING = frozenset({"it", "its", "itself", "them", "they", "themselves", "their", "theirs", "there", "it's",
                        "'s", START})
# particles that complete a verb ("back off", "put it down"): left out, the verb means something else
_PARTICLES = frozenset({"off", "up", "down", "out", "over", "away", "around", "round", "back", "in", "on", "aside",
                        "along", "about", "forward", "forwards", "backward", "backwards"})
# prepositions that make a relation of the word before them ("parallel to it", "clear of", "flush with")
_RELATION_PREPOSITIONS = frozenset({"to", "of", "with", "from"})
# a prohibition is never left out ("gentle, dont tump it over": what not to do is part of what was said)
# (besides the lexicon's `negation_particles`: not, n't, never)
_MORE_NEGATIONS = frozenset({"dont", "don't", "no", "without", "nor", "neither", "avoid", "avoiding", "w/o"})
# words that say where or how the robot ends up: a side or a place ("on your left", "behind it"), an
# orientation ("facing away"), a keep-away ("stay away"); a part holding one is never left out, nor an
# unknown word next to one ("diagonally behind": another region, SPEC 9.1; "on your left flibber")
_WHERE_WORDS = frozenset({"left", "right", "front", "back", "behind", "away", "beside", "between", "past",
                          "through", "around", "diagonally", "near", "far", "facing", "face", "stay", "keep",
                          "avoid"})
# words that stand for an object (besides the lexicon's `pronouns`: it, them, that): an unknown word
# before one is the verb of an object phrase ("circle it")
_MORE_PRONOUNS = frozenset({"this"})
# words that restrict what is meant ("touch only the red box"): left out, the request would say more
_RESTRICTING = frozenset({"only", "except", "unless", "exactly", "alone", "solely", "instead"})
# a number of times ("touch the crate x2", "twice"): part of what was asked
_REPEAT = re.compile(r"^(?:x\d+|\d+x|twice|thrice|times)$")
# numbers in words, and their homophones ("too" for "two", "for" is left: a preposition)
_NUMBER_WORDS = frozenset("zero one two three four five six seven eight nine ten eleven twelve fifteen twenty "
                          "thirty forty fifty hundred half quarter couple too".split())
_PUNCT = re.compile(r"[,;:.!?]+$")


def _core(token: str) -> str:
    """A typed token as a word: lower case, no surrounding punctuation ("shelf," -> "shelf")."""
    return re.sub(r"^[^\w']+|[^\w']+$", "", token.lower())


class _Sentence:
    """The typed words with what the search needs to know of each."""

    def __init__(self, instruction: str, unknown: frozenset[str], world, lex):
        from drake_dcg.inference.blame import SURFACE_WORDS, readable_words
        from drake_dcg.language.normalize import is_number, read_request

        determiners = frozenset(lex.function_words("determiners")) | _MORE_DETERMINERS
        negations = frozenset(lex.function_words("negation_particles")) | _MORE_NEGATIONS
        pronouns = frozenset(lex.function_words("pronouns")) | _MORE_PRONOUNS
        self.readable = readable_words(world, lex)  # the scene's name words, the floor: read, not unknown
        self.typed = instruction.split()
        self.cores = [_core(t) for t in self.typed]
        names = {w for n in world.names for w in re.split(r"[_\W\d]+", n.lower()) if len(w) > 1}
        units = set(lex.wording().units)
        colours = set(lex.colors)
        self.unknown: set[int] = set()
        self.naming: set[int] = set()   # tokens that name an object of the scene or a distance
        for k, w in enumerate(self.cores):
            pieces = (w,)
            if w and w not in unknown and not lex.is_known(w):
                try:
                    pieces = read_request(w, lex).tokens or (w,)  # "Im" -> "i am"
                except ValueError:
                    pieces = (w,)
            if any(p in unknown for p in pieces):
                self.unknown.add(k)
            for p in pieces:
                if p in _REFERRING or p in negations or p in _RESTRICTING or _REPEAT.match(p) or (
                        k in self.unknown and p in _PARTICLES):
                    self.naming.add(k)  # a pronoun names the object it refers to (SPEC 9.4); a prohibition stays
                elif (lex.type_of_noun(p) is not None or p in ("one", "ones") or p in colours or
                        (p in names and p not in SURFACE_WORDS) or is_number(p) or p in _NUMBER_WORDS or
                        p in units or re.match(r"^\d", p)):
                    self.naming.add(k)
                elif p in SURFACE_WORDS and k > 0 and any(
                        self.cores[j] in _PLACE_PREPOSITIONS for j in range(max(0, k - 3), k)):
                    self.naming.add(k)  # "put it on the floor": the floor as the place (SPEC 9.8)
        # an unknown word that heads a noun phrase ("the credenza", "that thingamajig") may name an object
        for k in sorted(self.unknown):
            j = k - 1
            # back over what may stand before a head: describing words, other unknown words, nouns of a
            # compound ("the table lamp": "lamp" is the head, "table" describes it)
            while j >= 0 and not _PUNCT.search(self.typed[j]) and (
                    self.cores[j] in colours or lex.adjective(self.cores[j]) is not None or j in self.unknown
                    or lex.type_of_noun(self.cores[j]) is not None or self.cores[j] in names):
                j -= 1  # a comma ends the phrase: "the red chair, gentle now"
            after = self.cores[k + 1] if k + 1 < len(self.cores) and not _PUNCT.search(self.typed[k]) else ""
            modifies = after and (lex.type_of_noun(after) is not None or after in self.unknown or
                                  lex.adjective(after) is not None)
            described = any(lex.type_of_noun(self.cores[i]) is not None or self.cores[i] in names
                            for i in range(j + 1, k))
            if not modifies and ((j >= 0 and self.cores[j] in determiners) or (described and (
                    j < 0 or self.cores[j] in _PLACE_PREPOSITIONS or _PUNCT.search(self.typed[j])))):
                self.naming.add(k)  # also without an article after a noun: "to wood table center"
        # an unknown word before an object phrase it is not inside ("then blorp the red cup", "keep way
        # the chair"): its verb or preposition; left out alone, the object would get another role
        for run in _runs(sorted(self.unknown)):  # a run of unknown words counts as one ("blorp zorp the cup")
            first, last = run[0], run[-1]
            nxt = self.cores[last + 1] if last + 1 < len(self.cores) and not _PUNCT.search(self.typed[last]) else ""
            prev = self.cores[first - 1] if first > 0 and not _PUNCT.search(self.typed[first - 1]) else ""
            starts_object = nxt in determiners or nxt in colours or lex.type_of_noun(nxt) is not None
            inside = prev in determiners or prev in colours or lex.adjective(prev) is not None
            if nxt and starts_object and not inside:
                self.naming.update(run)
            after = self.cores[last + 2] if last + 2 < len(self.cores) else ""
            if nxt in _RELATION_PREPOSITIONS and (after in determiners or after in _REFERRING or after in colours
                                                  or lex.type_of_noun(after) is not None or after in names):
                self.naming.update(run)  # "stand parallel to it": the relation itself
            if first - 1 in self.naming and (is_number(prev) or prev in _NUMBER_WORDS):
                self.naming.update(run)  # "2 fernlengths": the unit of a distance
            if nxt in pronouns:
                self.naming.update(run)  # "circle it": left out, "it" would be an object of nothing
            if nxt in _WHERE_WORDS or (prev in _WHERE_WORDS and first > 0 and first - 1 not in self.unknown):
                self.naming.update(run)  # "diagonally behind", "behind flibber", "on your left flibber"
            if prev in CLAUSE_WORDS and first > 1 and not _PUNCT.search(self.typed[last]):
                self.naming.update(run)  # "and reverse": the verb of a clause of its own
        for k in self.unknown:  # "halfway", "quarterway", "2nd": an amount or a distance of its own
            if re.match(r"^\d", self.cores[k]) or any(self.cores[k].startswith(n) for n in _NUMBER_WORDS if len(n) > 3):
                self.naming.add(k)
        for k, w in enumerate(self.cores):  # "that" / "this" standing for an object ("put that on the shelf")
            nxt = self.cores[k + 1] if k + 1 < len(self.cores) and not _PUNCT.search(self.typed[k]) else ""
            if w in ("that", "this", "those", "these") and not (
                    nxt and (lex.type_of_noun(nxt) is not None or nxt in colours or lex.adjective(nxt) is not None
                             or nxt in ("one", "ones") or k + 1 in self.unknown)):
                self.naming.add(k)
        self.segments = self._segments(lex)
        from drake_dcg.inference.blame import _is_verb

        self.verbs = {k for k, w in enumerate(self.cores) if w and k not in self.unknown and _is_verb(w, lex)}
        # a verb the lexicon knows, or a word saying where, is never left out: it is part of what was asked
        self.naming.update(self.verbs)
        self.naming.update(k for k, w in enumerate(self.cores) if k not in self.unknown and w in _WHERE_WORDS)

    def _segments(self, lex) -> list[tuple[int, ...]]:
        out, cur = [], []
        for k, (t, w) in enumerate(zip(self.typed, self.cores)):
            prev = self.cores[k - 1] if k else ""
            verb_runs_on = (k > 0 and "VB" in lex.tags(w) and prev not in _BEFORE_A_VERB and "VB" not in lex.tags(prev)
                            and not _PUNCT.search(self.typed[k - 1]))
            if cur and (w in CLAUSE_WORDS or verb_runs_on):
                out.append(tuple(cur))
                cur = []
            cur.append(k)
            if _PUNCT.search(t):
                out.append(tuple(cur))
                cur = []
        if cur:
            out.append(tuple(cur))
        return out

    def has_verb(self, dropped: frozenset[int]) -> bool:
        """Whether a word kept is a verb of the grammar or of SPEC 9.8's reader."""
        return any(k not in dropped and k in self.verbs for k in range(len(self.typed)))

    def kept(self, dropped: frozenset[int]) -> tuple[str, frozenset[int]]:
        """The words kept (as typed, dangling clause words and punctuation trimmed) and the
        tokens left out, those trimmed included."""
        keep = [k for k in range(len(self.typed)) if k not in dropped]
        gone = set(dropped)
        # a clause word or a "to" left at the start ("to put the block ...": "I'm fixin to" left out)
        while keep and (self.cores[keep[0]] in CLAUSE_WORDS or self.cores[keep[0]] == "to" and keep[0] - 1 in gone):
            gone.add(keep.pop(0))
        while keep and self.cores[keep[-1]] in CLAUSE_WORDS:
            gone.add(keep.pop())
        words = [self.typed[k] for k in keep]
        text = " ".join(words).strip(" ,;:")
        return text, frozenset(gone)

    def said(self, dropped: frozenset[int]) -> list[str]:
        """The parts left out, each a run of consecutive typed words ("i am fixin to sweep so")."""
        out, run = [], []
        for k in range(len(self.typed)):
            if k in dropped:
                run.append(self.typed[k])
            elif run:
                out.append(" ".join(run).strip(" ,;:"))
                run = []
        if run:
            out.append(" ".join(run).strip(" ,;:"))
        return [p for p in out if p]


def _runs(positions: list[int]) -> list[list[int]]:
    """Consecutive positions grouped ([1, 2, 5] -> [[1, 2], [5]])."""
    out: list[list[int]] = []
    for k in positions:
        if out and out[-1][-1] == k - 1:
            out[-1].append(k)
        else:
            out.append([k])
    return out


def _candidates(s: _Sentence) -> list[frozenset[int]]:
    """Sets of tokens to leave out, fewest words first; none that would leave out a naming token."""
    base = frozenset(s.unknown)
    if base & s.naming:
        return []
    droppable = [frozenset(seg) for seg in s.segments if not (set(seg) - base) & s.naming]
    out: set[frozenset[int]] = set()
    if base:
        out.add(base)
    for n in range(1, MAX_SEGMENTS + 1):
        for segs in itertools.combinations(droppable, n):
            d = base.union(*segs)
            if len(d) < len(s.typed):
                out.add(d)
    if base:
        # a segment left out must hold an unknown word or stand next to one left out: the words
        # around what is unknown, not some other clause of the sentence
        out = {d for d in out if d == base or all(_touches(seg, d, base) for seg in _segments_in(d, s))}
    return sorted(out, key=lambda d: (len(d), sorted(d)))


def _segments_in(dropped: frozenset[int], s: _Sentence) -> list[frozenset[int]]:
    return [frozenset(seg) for seg in s.segments if set(seg) <= dropped]


def _touches(seg: frozenset[int], dropped: frozenset[int], base: frozenset[int]) -> bool:
    """A left-out segment holds an unknown word or is joined to the unknown words by left-out ones."""
    if seg & base:
        return True
    lo, hi = min(seg), max(seg)
    k = lo - 1
    while k in dropped:
        if k in base:
            return True
        k -= 1
    k = hi + 1
    while k in dropped:
        if k in base:
            return True
        k += 1
    return False


def _search(s: _Sentence, grounded, start: float, tries: int):
    """([(text, left out, grounding)], more unknown words a reading named, readings tried so far)."""
    found: list = []
    seen: dict[frozenset, int] = {}
    size = None
    more: list[str] = []
    for dropped in _candidates(s):
        if tries >= MAX_TRIES or time.perf_counter() - start > BUDGET_S:
            break
        if size is not None and len(dropped) > size:
            break
        text, gone = s.kept(dropped)
        if not text or gone & s.naming or (0 in gone and not s.has_verb(gone)):
            continue  # a verb left out from the start would read the rest as "go to" it ("gehe zur ...")
        tries += 1
        try:
            g = grounded(text)
        except UnknownWordError as e:
            # a word the first refusal did not name ("where it belongs" once "fixin ..." is gone)
            new = [w for w in unknown_words(e) if w in s.cores and w not in more and w not in s.readable and
                   not any(s.cores[k] == w for k in s.unknown)]
            if new and size is None:
                more.extend(new)
                return [], more, tries
            continue
        except ValueError:
            continue
        if g.question is not None or g.conflicts or not g.explicit:
            continue
        size = len(dropped)
        key = frozenset(g.alternative_sets)
        if key in seen:
            continue
        seen[key] = len(found)
        found.append((text, gone, g))
        if len(found) >= MAX_OPTIONS:
            break
    return found, more, tries


def unknown_words(error: Exception) -> tuple[str, ...]:
    """The words an unknown-word refusal names, in order ("i", "am", "fixin")."""
    if isinstance(error, UnknownWordError):
        return tuple(dict.fromkeys(w for w, _, _ in error.unknown))
    return ()


def confirming_question(error: Exception, instruction: str, world, lex,
                        grounded: Callable[[str], Grounding]) -> Question | None:
    """The question offering the readings with the fewest goal-free words left out, or None.

    `grounded(text)` is the front end's whole grounding of `text` (raising when it is refused)."""
    if not isinstance(error, (UnknownWordError, UnparseableError)) or "; also, " in str(error):
        return None  # something else of the sentence cannot be done: that refusal stands as it is
    if isinstance(error, UnparseableError) and error.position is None:
        return None  # the words ran out ("go to the red box and"): something is missing, not too much
    words = unknown_words(error)
    start = time.perf_counter()
    tries = 0
    for _ in range(MAX_REREADS + 1):
        s = _Sentence(instruction, frozenset(words), world, lex)
        if words and not s.unknown:
            return None  # the unknown words are not where the person typed them: nothing safe to leave out
        found, more, tries = _search(s, grounded, start, tries)
        if found or not more:
            break
        words = (*words, *more)  # words a reading showed to be unknown too: every one is named
    if not found:
        return None
    options = []
    for text, gone, g in found:
        left = s.said(gone)
        extra = dict(g.extra or {})
        extra["ignored"] = [*extra.get("ignored", []), *left]
        extra["confirmed_dropped"] = left
        g = replace(g, instruction=instruction, extra=extra)
        options.append(Option(text, g, frozenset(w for w in re.findall(r"[a-z']+", text.lower())),
                              (text.lower(), f"'{text.lower()}'"), dropped=tuple(left)))
    return Question(_text(error, words, options), tuple(options), instruction, "confirm", (), error,
                    unknown=tuple(words))


def _text(error: Exception, words: tuple[str, ...], options: list[Option]) -> str:
    """ "I do not know 'fixin', 'sweep'. Did you mean 1: 'put ...' (leaving out '...')?" """
    if words:
        head = "I do not know " + ", ".join(f"'{w}'" for w in words) + "."
    else:
        head = f"I cannot read all of it as one instruction ({str(error).rstrip('.')})."
    said = [f"{k}: '{o.answer}' (leaving out " + ", ".join(f"'{p}'" for p in o.dropped) + ")"
            for k, o in enumerate(options, 1)]
    listed = said[0] if len(said) == 1 else ", ".join(said[:-1]) + ", or " + said[-1]
    return f"{head} Did you mean {listed}?"
