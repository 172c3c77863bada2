"""Typed errors for instructions the language front end cannot take.

Every one is a ValueError (the CLI answers them with exit 2) whose message
names the problem and where it is, so a user can rephrase.
"""
from __future__ import annotations

import re


class InstructionError(ValueError):
    """An instruction that cannot be parsed; the message says why and where."""


class EmptyInstructionError(InstructionError):
    """Nothing to parse (empty, blank or punctuation only)."""

    def __init__(self, message: str = "the instruction is empty: say what the robot should do, "
                                      "e.g. \"go to the red box\""):
        super().__init__(message)


class TooLongError(InstructionError):
    """More tokens than the parser accepts (bounds parse time)."""

    def __init__(self, n_tokens: int, limit: int):
        self.n_tokens, self.limit = n_tokens, limit
        super().__init__(f"the instruction has {n_tokens} words; at most {limit} are accepted: "
                         f"give one shorter goal at a time")


def _bare(word: str) -> str:
    """A word as compared for its place: lower case, without the punctuation around it ("Floor," ->
    "floor"); a word that is all punctuation ("=", "+") stays as it is."""
    return re.sub(r"^[^\w'+=-]+|[^\w'+=-]+$", "", word.lower()) or word.lower()


def _starts_at(words: list[str], k: int, phrase: str) -> bool:
    """Does `phrase` stand at words[k]? A clitic split off by the tokenizer counts as joined
    ("don't" stands at "do n't")."""
    tail = re.sub(r" (n't|'\w+)\b", r"\1", " ".join(_bare(w) for w in words[k:k + len(phrase.split()) + 1]))
    want = " ".join(_bare(w) for w in phrase.split())
    return tail == want or tail.startswith(want + " ")


def shown_position(words: list[str], phrase: str, position: int, used: frozenset[int] = frozenset()) -> int | None:
    """Where `phrase` stands in `words`, the words a message quotes: `position` (from 0) when it
    stands there, else its nearest place, preferring one at or after `position` (a word found in a
    re-read part of the sentence is counted from that part's start), None when it is not there.
    A message's word numbers must count the words it quotes, whatever text the number came from."""
    places = [k for k in range(len(words)) if k not in used and _starts_at(words, k, phrase)]
    if position in places:
        return position
    after = [k for k in places if k > position]
    return min(after) if after else (max(places) if places else None)


def placed_clause(clause: str, shown: str) -> str:
    """`clause` (an "also, ..." part of a message) with each '"PHRASE" (word N)' numbered where
    PHRASE stands in `shown`, the words the message quotes; the number is left out when the phrase
    is not among them (a number that points elsewhere is worse than none)."""
    words = shown.split()
    if not words:
        return clause

    def renumber(m: re.Match) -> str:
        k = shown_position(words, m.group(1), int(m.group(2)) - 1)
        return f'"{m.group(1)}"' + (f" (word {k + 1})" if k is not None else "")
    return re.sub(r'"([^"]+)" \(word (\d+)\)', renumber, clause)


class UnknownWordError(InstructionError):
    """Words outside the lexicon, all named at once (SPEC 8.4).

    `unknown` lists (word, position from 0, suggestion or None) for every unknown word;
    `word`, `position` and `suggestion` are the first one's. A suggestion is only made when a
    lexicon word is within one or two edits (never a silent correction). `also` is the message
    of what else the sentence asks that cannot be done (an out-of-scope phrase, a bad distance),
    so one answer names everything to change.
    """

    def __init__(self, word: str, position: int, suggestion: str | None, instruction: str = "",
                 others: tuple[tuple[str, int, str | None], ...] = (), also: str = ""):
        self.word, self.position, self.suggestion, self.also = word, position, suggestion, also
        self.instruction = instruction  # the words as read, which the message quotes
        self.unknown = ((word, position, suggestion), *others)
        where = f' of "{instruction}"' if instruction else ""
        # the numbers shown count the words quoted (positions may count another text's tokens)
        shown, used = instruction.split(), set()
        at = []
        for w, pos, _ in self.unknown:
            k = shown_position(shown, w, pos, frozenset(used)) if shown else None
            k = pos if k is None else k
            used.add(k)
            at.append(k)

        def one(w: str, pos: int, sug: str | None) -> str:
            hint = f' (did you mean "{sug}"?)' if sug else ""
            return f'unknown word "{w}" at word {pos + 1}{hint}'

        if len(self.unknown) == 1:
            hint = f' (did you mean "{suggestion}"?)' if suggestion else ""
            head = f'unknown word "{word}" at word {at[0] + 1}{where}{hint}'
        else:
            head = "; ".join(one(w, k, sug) for (w, _, sug), k in zip(self.unknown, at)) + (
                f" (in \"{instruction}\")" if instruction else "")
        say = ("say it with words the robot knows (`drake-dcg scene` lists what each object can be called), "
               "or add words with a lexicon file (see DRAKE_DCG_LEXICON)")
        also_shown = placed_clause(also, instruction) if instruction else also
        super().__init__(f"{head}: {say}" + (f"; also, {also_shown}" if also else ""))


class UnparseableError(InstructionError):
    """Known words in an order the grammar does not accept.

    `position` is the first token (from 0) that cannot continue any instruction
    begun by the words before it (None if the words run out first);
    `prefix` the longest start of the instruction that is itself a complete one ("" if none);
    `nearby` an accepted instruction one edit away, offered as "did you mean" (None if none).
    """

    def __init__(self, message: str, position: int | None = None, prefix: str = "", nearby: str | None = None):
        self.position, self.prefix, self.nearby = position, prefix, nearby
        super().__init__(message)


class OutOfScopeError(InstructionError):
    """A request SPEC section 3 puts out of scope (sequences, carrying, turning in place, stopping)."""

    def __init__(self, phrase: str, position: int, what: str, say: str):
        self.phrase, self.position, self.what, self.say = phrase, position, what, say
        super().__init__(f'"{phrase}" (word {position + 1}) asks for {what}, which is not supported: {say}')


class DistanceError(InstructionError):
    """A stated distance SPEC 8.1 cannot take: a number without a unit, or one outside
    [0.05, 20] m. `number` is the words as typed, `position` the token (from 0)."""

    def __init__(self, number: str, position: int, problem: str):
        self.number, self.position, self.problem = number, position, problem
        super().__init__(f'"{number}" (word {position + 1}) {problem}')


class QuestionError(InstructionError):
    """SPEC 9.4: a question, where the robot takes instructions."""

    def __init__(self, instruction: str):
        self.instruction = instruction
        super().__init__(f'"{instruction.strip()}" is a question: the robot takes instructions, not questions; '
                         f'say what it should do, e.g. "go to the red box" (`drake-dcg scene` lists the objects)')


class CannotDoError(InstructionError):
    """SPEC 9.4: pushing, opening, kicking ... an object: named as something the robot cannot do."""

    def __init__(self, verb: str, position: int, phrase: str):
        self.verb, self.position, self.phrase = verb, position, phrase
        super().__init__(f'"{phrase}" (word {position + 1}): the robot cannot {verb} objects; it can go to, '
                         f'face, touch or avoid them (e.g. "go to the fridge" or "touch the box")')


class ReasonNamesObjectError(InstructionError):
    """SPEC 9.4 / 9.6: a reason or comment that names an object of the scene; ignoring it
    would drop part of what was said."""

    def __init__(self, clause: str, named: str):
        self.clause, self.named = clause, named
        super().__init__(f'I did not understand what to do with "{named}" in "{clause}": a reason or comment '
                         f'is ignored only when it names no object: say what to do with it as a goal of its own '
                         f'(e.g. "..., then face it") or leave it out')


class SpellingChoiceError(InstructionError):
    """SPEC 9.5 (c): several readings of the unknown words ground to different sets; until
    questions land (9.7) the instruction exits 2 naming the options."""

    def __init__(self, words: str, options: list[str], readings=()):
        self.options = tuple(options)
        self.readings = tuple(readings)  # each option's corrections, ((typed, read), ...), in order
        listed = "; ".join(f"{k} {o}" for k, o in enumerate(options, 1))
        super().__init__(f'"{words}" can be read in {len(options)} ways that mean different things: {listed}; '
                         f'type the word you meant')


class DroppedPhraseError(InstructionError):
    """SPEC 9.6: the answer would leave out an object phrase or a stated distance of the instruction."""

    def __init__(self, phrase: str, what: str = "do with"):
        self.phrase = phrase
        super().__init__(f"I did not understand what to {what} '{phrase}': rephrase so that it is a goal, a "
                         f"place or something to avoid (e.g. \"go to the box without going near the chair\")")
