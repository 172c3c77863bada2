"""Token normalisation before parsing: courtesy and framing dropped, numbers with units.

SPEC 8.4: courtesy, greetings and framing ("could you ... please?", "hey robot,", "thanks")
add nothing, so they are dropped here, by the lexicon's `courtesy` lists, before the
grammar sees the words. SPEC 8.1: a distance is a number and a unit; number words ("two
metres", "a metre", "half a metre") and glued units ("50cm", "1.5m") become one numeric
token followed by its unit token. The numbers are checked here (a unit present, the
distance inside [0.05, 20] m) so a bad one exits 2 naming it; what a distance *means*
(within, at least, about) is left to the grounding model (drake_dcg.inference).

Every function takes and returns (position, token) pairs, so the parser's errors still
name the position of a word in the instruction as typed.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from drake_dcg.language.errors import DistanceError
from drake_dcg.language.word_classes import (by_first as _by_first, goal_free_words, is_goal_free,  # noqa: F401
                                          is_object_word as _is_object_word)
from drake_dcg.lexicon import Lexicon, LexiconError
from drake_dcg.symbols import DISTANCE_MAX_M, DISTANCE_MIN_M

Pair = tuple[int, str]
# a number as typed: "2", "1.5", ".5" (0.5), "-1" (its sign kept so check_numbers refuses it)
NUMBER = re.compile(r"^-?(?:\d+(?:\.\d+)?|\.\d+)$")
_COMMA_NUMBER = re.compile(r"^-?\d+(?:,\d+)+")  # as the tokenizer keeps it: "1,5", "1,5m", "1,500"
_GLUED = re.compile(r"^(-?(?:\d+(?:\.\d+)?|\.\d+))([^\W\d_]+)$")
# The terminal every number is parsed as (numbers are an open class; the grammar has one word for them).
NUMBER_TERMINAL = "#num"


def is_comma_number(token: str) -> bool:
    """A number typed with a comma ("1,5", "1,500m"): refused by check_numbers, never an unknown word."""
    return bool(_COMMA_NUMBER.match(token))


def is_number(token: str) -> bool:
    return bool(NUMBER.match(token))


def _starts(pairs: list[Pair], i: int, phrase: tuple[str, ...]) -> bool:
    return tuple(t for _, t in pairs[i:i + len(phrase)]) == phrase


_ORDERED: dict[int, tuple] = {}


def _ordered(lex: Lexicon) -> tuple:
    """The courtesy and number phrases longest first, and the first words of each list (once per lexicon)."""
    w = lex.wording()
    key = id(w)
    if key not in _ORDERED:
        if len(_ORDERED) > 16:
            _ORDERED.clear()
        by_len = lambda ps: tuple(sorted(ps, key=len, reverse=True))  # noqa: E731
        _ORDERED[key] = (w, by_len(w.courtesy_leading), by_len(w.courtesy_trailing), by_len(w.courtesy_anywhere),
                         tuple(sorted(w.numbers.items(), key=lambda kv: -len(kv[0]))),
                         frozenset(p[0] for p in w.courtesy_leading), frozenset(p[-1] for p in w.courtesy_trailing),
                         frozenset(p[0] for p in w.courtesy_anywhere), frozenset(p[0] for p in w.numbers))
    return _ORDERED[key][1:]


def drop_courtesy(pairs: list[Pair], lex: Lexicon) -> list[Pair]:
    """Pairs without the lexicon's courtesy phrases (leading ones at the start, repeatedly;
    trailing ones at the end; the rest anywhere). "would you mind going" keeps "go"."""
    w = lex.wording()
    leading, trailing, anywhere, _, lead_first, trail_last, any_first, _ = _ordered(lex)
    out = list(pairs)
    changed = True
    while changed and out:
        changed = False
        for phrase in (leading if out[0][1] in lead_first else ()):
            if len(out) > len(phrase) and _starts(out, 0, phrase):
                after_ing = phrase in w.before_ing
                out = out[len(phrase):]
                if after_ing:
                    base = lex.verb_base(out[0][1])
                    if base and base != out[0][1]:
                        out[0] = (out[0][0], base)
                changed = True
                break
        for phrase in (trailing if out and out[-1][1] in trail_last else ()):
            n = len(phrase)
            if len(out) > n and _starts(out, len(out) - n, phrase):
                out = out[:-n]
                changed = True
                break
    kept: list[Pair] = []
    i = 0
    while i < len(out):
        hit = None if out[i][1] not in any_first else \
            next((p for p in anywhere if _starts(out, i, p) and len(out) > len(p)), None)
        if hit is not None:
            i += len(hit)
            continue
        kept.append(out[i])
        i += 1
    return kept


def read_numbers(pairs: list[Pair], lex: Lexicon) -> list[Pair]:
    """Numbers as one numeric token before their unit: "50cm" -> 50 cm, "two feet" -> 2 feet,
    "half a metre" -> 0.5 metre. A number word not before a unit stays a word."""
    w = lex.wording()
    split: list[Pair] = []
    for pos, tok in pairs:
        m = _GLUED.match(tok)
        if m and m.group(2) in w.units:
            split += [(pos, m.group(1)), (pos, m.group(2))]
        else:
            split.append((pos, tok))
    out: list[Pair] = []
    i = 0
    _, _, _, words, _, _, _, num_first = _ordered(lex)
    while i < len(split):
        for phrase, value in (words if split[i][1] in num_first else ()):
            n = len(phrase)
            if _starts(split, i, phrase) and i + n < len(split) and split[i + n][1] in w.units:
                out.append((split[i][0], f"{value:g}"))
                i += n
                break
        else:
            out.append(split[i])
            i += 1
    return out


def check_numbers(pairs: list[Pair], lex: Lexicon) -> None:
    """SPEC 8.1: every number has a unit and the distance lies in [0.05, 20] m (DistanceError)."""
    units = lex.wording().units
    for k, (pos, tok) in enumerate(pairs):
        if _COMMA_NUMBER.match(tok):  # "1,5 m": a decimal comma (1.5) or a thousands comma (15)? never guessed
            digits = re.match(r"-?[\d,]+", tok).group(0)
            point = digits.replace(",", ".", 1) if digits.count(",") == 1 else None
            plain = digits.replace(",", "")
            raise DistanceError(tok, pos, "has a comma in it, which is read neither as a decimal point nor as a "
                                          "thousands separator: write " + (f'"{point}" (a decimal point) or ' if point
                                                                           else "") + f'"{plain}" (no comma)')
        if not is_number(tok):
            continue
        unit = pairs[k + 1][1] if k + 1 < len(pairs) else None
        if unit not in units:
            raise DistanceError(tok, pos, "is a number without a unit: say how far, e.g. "
                                          f'"{tok} m", "{tok} cm" or "{tok} ft"')
        metres = float(tok) * units[unit]
        if not DISTANCE_MIN_M <= round(metres, 3) <= DISTANCE_MAX_M:
            raise DistanceError(f"{tok} {unit}", pos, f"is {metres:g} m, outside the distances a goal can "
                                                      f"take ({DISTANCE_MIN_M:g} to {DISTANCE_MAX_M:g} m): "
                                                      f"give a distance in that range")


def normalize(pairs: list[Pair], lex: Lexicon) -> list[Pair]:
    """Courtesy dropped, numbers read and checked (raises DistanceError)."""
    out = read_numbers(drop_courtesy(pairs, lex), lex)
    check_numbers(out, lex)
    return out


def metres(number: str, unit: str, lex: Lexicon) -> float:
    """A number token and its unit word, in metres, rounded to the millimetre."""
    return round(float(number) * lex.wording().units[unit], 3)


# --------------------------------------------------------------------------- SPEC 9.4 / 9.5
# Round 3's first step of the front end (ARCHITECTURE.md: normalise -> parse -> structure ->
# ground -> check). The words people add around a request are read here, as data of the
# lexicon's `front_end` section: contractions, typing abbreviations, framing, learners' forms,
# goal-free words (hedges, reasons, manner), questions and verbs the robot cannot do. What is
# skipped is reported (`Reading.ignored`), never dropped silently; what it changes in the words
# is a new text the parser reads as before.

@dataclass(frozen=True)
class Reading:
    """The words to parse after normalisation, and what normalising did to the instruction."""

    tokens: tuple[str, ...]
    ignored: tuple[str, ...] = ()   # goal-free words and clauses skipped, as typed (SPEC 9.4)
    speed: float = 1.0              # SPEC 9.4 manner: 0.5 for "slowly", "gently", "carefully"
    manner: tuple[str, ...] = ()    # the words that set the speed, as typed
    read_as: tuple[tuple[str, str], ...] = ()  # texting shorthand read as a word ("2" as "to"), reported

    @property
    def text(self) -> str:
        return " ".join(self.tokens)


@dataclass(frozen=True)
class _Rules:
    contractions: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...]
    is_after: frozenset[str]
    abbreviations: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...]
    framing: tuple[tuple[str, ...], ...]
    rewrites: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...]
    hedges: tuple[tuple[str, ...], ...]
    manner: tuple[tuple[tuple[str, ...], float], ...]
    reasons: tuple[tuple[str, ...], ...]
    reasons_subject: tuple[tuple[str, ...], ...]
    subjects: frozenset[str]
    questions: tuple[tuple[str, ...], ...]
    cannot_do: tuple[tuple[tuple[str, ...], str], ...]
    arrival: tuple[tuple[str, ...], ...]
    in_order: tuple[tuple[str, ...], ...]
    goal_free: frozenset[str] = frozenset()
    digit_words: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...] = ()
    self_corrections: tuple[tuple[str, ...], ...] = ()
    homophones: tuple[tuple[str, str, str, str], ...] = ()  # (typed, read, context before, context after)


_RULES: dict[str, _Rules] = {}


def _rules(lex: Lexicon) -> _Rules:
    """The lexicon's `front_end` section as token sequences, longest first (once per lexicon)."""
    key = lex.digest()
    if key in _RULES:
        return _RULES[key]
    raw = lex.raw.get("front_end") or {}
    if not isinstance(raw, dict):
        raise LexiconError(f"{', '.join(lex.sources)}: front_end: a mapping expected")

    def seq(text) -> tuple[str, ...]:
        return tuple(str(text).lower().split())

    def phrases(name: str) -> tuple[tuple[str, ...], ...]:
        value = raw.get(name) or []
        if not isinstance(value, list):
            raise LexiconError(f"{', '.join(lex.sources)}: front_end.{name}: a list of phrases expected")
        return tuple(sorted({seq(p) for p in value if str(p).strip()}, key=len, reverse=True))

    def mapping(name: str, value_of=seq) -> tuple:
        value = raw.get(name) or {}
        if not isinstance(value, dict):
            raise LexiconError(f"{', '.join(lex.sources)}: front_end.{name}: a mapping expected")
        try:
            items = [(seq(k), value_of(v)) for k, v in value.items()]
        except (TypeError, ValueError):
            raise LexiconError(f"{', '.join(lex.sources)}: front_end.{name}: bad entry") from None
        return tuple(sorted(items, key=lambda kv: len(kv[0]), reverse=True))

    homophones = []
    for typed, spec in (raw.get("homophones") or {}).items():
        if not isinstance(spec, dict) or "read" not in spec:
            raise LexiconError(f"{', '.join(lex.sources)}: front_end.homophones.{typed}: {{read: WORD, before: "
                               f"CLASS}} or {{read: WORD, between: [CLASS, CLASS]}} expected")
        before, after = ("", spec["before"]) if "before" in spec else tuple(spec.get("between") or ("", ""))
        homophones.append((str(typed).lower(), str(spec["read"]).lower(), str(before), str(after)))
    rules = _Rules(mapping("contractions"), frozenset(w for p in phrases("is_after") for w in p),
                   mapping("abbreviations"), phrases("framing"), mapping("rewrites"), phrases("hedges"),
                   mapping("manner", float),
                   tuple(sorted(set(phrases("reasons")) | set(phrases("comment_openers")), key=len, reverse=True)),
                   phrases("reasons_subject"),
                   frozenset(w for p in phrases("subjects") for w in p), phrases("question_openers"), mapping("cannot_do", str), phrases("arrival"),
                   phrases("in_order"), frozenset(w for p in phrases("goal_free") for w in p),
                   mapping("digit_words"), phrases("self_corrections"), tuple(homophones))
    if len(_RULES) > 16:
        _RULES.clear()
    _RULES[key] = rules
    return rules


def _spans(instruction: str, tokens: list[str]) -> list[tuple[int, int]]:
    """Character span of each token in `instruction` (tokens are lower-cased substrings of it)."""
    from drake_dcg.language.tokenize import _QUOTES

    low = instruction.lower().translate(_QUOTES)
    if len(low) != len(instruction):
        low = instruction.lower()
    spans, at = [], 0
    for tok in tokens:
        k = low.find(tok, at)
        if k < 0:
            spans.append((at, at))
            continue
        spans.append((k, k + len(tok)))
        at = k + len(tok)
    return spans


class _View:
    """The words of working tokens, read in place (indexing is O(1), a slice is a list)."""

    __slots__ = ("items",)

    def __init__(self, items: list[tuple[int, str]]):
        self.items = items

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [w for _, w in self.items[k]]
        return self.items[k][1]

    def __len__(self) -> int:
        return len(self.items)

    def __iter__(self):
        return (w for _, w in self.items)


class _Words:
    """Working tokens, each with the index of the typed token it comes from (-1: inserted)."""

    def __init__(self, instruction: str, tokens: list[str]):
        self.instruction = instruction
        self.spans = _spans(instruction, tokens)
        self.items: list[tuple[int, str]] = list(enumerate(tokens))
        gaps = [instruction[self.spans[i - 1][1]:self.spans[i][0]] if i else "" for i in range(len(tokens))]
        self.comma_before = {i for i, g in enumerate(gaps) if "," in g or ";" in g}

    @property
    def words(self) -> "_View":
        return _View(self.items)

    def at(self, i: int, phrase: tuple[str, ...]) -> bool:
        items = self.items
        if i + len(phrase) > len(items):
            return False
        return all(items[i + k][1] == w for k, w in enumerate(phrase))

    def typed(self, i: int, j: int) -> str:
        """The typed text of working tokens i..j-1 (from their typed tokens' spans)."""
        src = [k for k, _ in self.items[i:j] if k >= 0]
        if not src:
            return " ".join(self.words[i:j])
        return self.instruction[self.spans[min(src)][0]:self.spans[max(src)][1]]

    def comma_at(self, i: int) -> bool:
        """A comma (or semicolon) was typed just before working token i."""
        return 0 <= i < len(self.items) and self.items[i][0] in self.comma_before and \
            (i == 0 or self.items[i - 1][0] != self.items[i][0])

    def replace(self, i: int, n: int, words: tuple[str, ...]) -> None:
        src = self.items[i][0] if i < len(self.items) else -1
        self.items[i:i + n] = [(src, w) for w in words]


def _first_at(ws: "_Words", i: int, table):
    """The first (longest) entry of `table` whose phrase starts at working token i, or None."""
    for entry in _by_first(table).get(ws.items[i][1], ()):
        if ws.at(i, entry[0] if isinstance(entry[0], tuple) else entry):
            return entry
    return None


def _replace_all(ws: _Words, table, where=None) -> None:
    """Every phrase of `table` (phrase, replacement; longest first) replaced, left to right."""
    by_first = _by_first(table)
    i = 0
    while i < len(ws.items):
        for phrase, repl in by_first.get(ws.items[i][1], ()):
            if ws.at(i, phrase) and (where is None or where(ws, i, phrase)):
                ws.replace(i, len(phrase), repl)
                i += max(len(repl), 1) - 1
                break
        i += 1


def _starts_object(word: str, lex: Lexicon) -> bool:
    """`word` can start a noun phrase naming an object (a determiner, pronoun, colour, size, noun)."""
    tags = set(lex.tags(word))
    return bool(tags & {"DT", "PRP$", "PRP"}) or word in lex.colors or lex.adjective(word) is not None \
        or _is_object_word(word, lex) or word in lex.counts()


_SUBJECT_PRONOUNS = frozenset({"i", "you", "we", "they", "he", "she"})


def _names_object(words: list[str], lex: Lexicon) -> str | None:
    """The first word of `words` that names an object: a noun of a type, or a pronoun that is
    not the dummy subject of "it's late" / "it is done"."""
    pronouns = lex.function_words("pronouns")
    for k, w in enumerate(words):
        after_subject = k > 0 and words[k - 1] in _SUBJECT_PRONOUNS  # "so I can ...": the modal, not the can
        if _is_object_word(w, lex) and not after_subject:
            return w
        if w in pronouns and w != "that":
            nxt = words[k + 1] if k + 1 < len(words) else ""
            if nxt not in ("is", "'s", "was", "would", "will", "gets", "looks", "seems"):
                return w
    return None


def read_request(instruction: str, lex: Lexicon) -> Reading:
    """SPEC 9.4 / 9.5's normalisation of a typed instruction (before the parser's own checks).

    Raises QuestionError, CannotDoError, ReasonNamesObjectError (InstructionErrors, exit 2)."""
    from drake_dcg.language.errors import CannotDoError, QuestionError, ReasonNamesObjectError
    from drake_dcg.language.tokenize import tokenize

    rules = _rules(lex)
    tokens = tokenize(instruction) if isinstance(instruction, str) else []
    if not tokens:
        return Reading(tuple(tokens))
    ws = _Words(instruction, tokens)
    ignored: list[tuple[int, str]] = []  # (typed position, text), sorted at the end
    # contractions ("'s" only after it / that / what ...), then typing abbreviations
    _replace_all(ws, rules.contractions, lambda w, i, p: p != ("'s",) or (i > 0 and w.words[i - 1] in rules.is_after))
    _replace_all(ws, rules.abbreviations)
    read_as = _digit_words(ws, lex, rules) + _homophones(ws, lex, rules)
    _self_corrections(ws, lex, rules, ignored)
    _part_thing(ws, lex, ignored)
    # colloquial and dialect wording: Southern US, kitchen calls, Russian L1 (language.colloquial_forms)
    from drake_dcg.language.colloquial_forms import reword as colloquial_reword

    colloquial_reword(ws, lex, ignored, read_as)
    # formal / procedural and British wording (language.register_forms), each change reported
    from drake_dcg.language.register_forms import reword as register_reword

    register_reword(ws, lex, ignored, read_as)
    # technicians' notation: arrows, "&&", ";", goto, w/ gripper (language.terse_forms), each reported
    from drake_dcg.language.terse_forms import reword as terse_reword

    terse_reword(ws, lex, ignored, read_as)
    # a question: the robot takes instructions (SPEC 9.4)
    lead = _skip_leading(ws, lex, rules, 0)
    if any(ws.at(lead, q) for q in rules.questions):
        raise QuestionError(instruction)
    # framing and courtesy at the start (not listed: SPEC 9.4 absorbs them), learners' forms
    for _ in range(3):
        lead = _skip_leading(ws, lex, rules, 0)
        if lead and lead < len(ws.items):
            del ws.items[:lead]
        _skip_leading_goal_free(ws, lex, rules, ignored)  # "well hey there sugar, could you ..."
        # "you go to X" as a request: only at the start ("before you go to X, face Y" keeps its "you")
        _replace_all(ws, rules.rewrites, lambda w, i, p: i == 0 or p[0] not in rules.subjects)
    # reasons and comments after the request: to the end, or to the next stage of a list
    i = 1
    while i < len(ws.items):
        opener = _first_at(ws, i, rules.reasons)
        if opener is None and _first_at(ws, i, rules.reasons_subject) is not None:
            nxt = ws.words[i + 1] if i + 1 < len(ws.items) else ""
            if nxt in rules.subjects or nxt == "that":
                opener = ("so",)
        if opener is None:
            i += 1
            continue
        j = i + len(opener)
        stage = lex.function_words("stage_adverbs")
        while j < len(ws.items) and not (ws.comma_at(j) and ws.words[j] in stage):
            j += 1
        clause = ws.typed(i, j)
        named = _names_object(ws.words[i + len(opener):j], lex)
        if named is not None:
            raise ReasonNamesObjectError(clause, named)
        ignored.append((ws.items[i][0], clause))
        del ws.items[i:j]
    # manner: the speed, or ignored and said so
    speed, manner = 1.0, []
    i = 0
    while i < len(ws.items):
        hit = _first_at(ws, i, rules.manner)
        if hit is None:
            i += 1
            continue
        phrase, factor = hit
        text = ws.typed(i, i + len(phrase))
        if factor < 1.0:
            speed = min(speed, factor)
            manner.append(text)
        else:
            ignored.append((ws.items[i][0], text))
        del ws.items[i:i + len(phrase)]
    # hedges ("a little" / "a bit" only where no noun phrase follows: "a little box" is one)
    i = 0
    while i < len(ws.items):
        hedge = _first_at(ws, i, rules.hedges)
        if hedge is not None and hedge[0] == "a":
            nxt = ws.words[i + len(hedge)] if i + len(hedge) < len(ws.items) else ""
            if _is_object_word(nxt, lex) or nxt in lex.colors or lex.adjective(nxt) is not None:
                hedge = None
        if hedge is None:
            i += 1
            continue
        ignored.append((ws.items[i][0], ws.typed(i, i + len(hedge))))
        del ws.items[i:i + len(hedge)]
    # verbs the robot cannot do to an object (SPEC 9.4: named, never "unknown word")
    for i in range(len(ws.items)):
        hit = _first_at(ws, i, rules.cannot_do)
        if hit is None:
            continue
        phrase, verb = hit
        nxt = ws.words[i + len(phrase)] if i + len(phrase) < len(ws.items) else ""
        if _starts_object(nxt, lex):  # "open the fridge", "roll it"; not "close to X", "roll to X"
            raise CannotDoError(verb, ws.items[i][0], ws.typed(i, min(len(ws.items), i + len(phrase) + 3)))
    _stage_lists(ws, lex, rules)
    _participles(ws, lex)
    _keep_distance(ws, lex, ignored)
    _learner_order(ws, lex)
    while ws.items and ws.words[0] in ("and", "then") and len(ws.items) > 1:
        del ws.items[0]
    ignored.sort()
    return Reading(tuple(ws.words), tuple(t for _, t in ignored), speed, tuple(manner), tuple(read_as))


def _digit_words(ws: _Words, lex: Lexicon, rules: _Rules) -> list[tuple[str, str]]:
    """Texting shorthand "2" / "4" for "to" / "for" where no unit follows and a place or an object
    does ("go 2 the red box", "move it 2 the left"): a number there would be refused for its
    missing unit (SPEC 8.1), so the word reading takes nothing from a distance. Reported."""
    units = lex.wording().units
    out = []
    for i in range(len(ws.items)):
        hit = _first_at(ws, i, rules.digit_words)
        if hit is None or i == 0:
            continue
        nxt = ws.words[i + 1] if i + 1 < len(ws.items) else ""
        if ws.words[i - 1] in ("the", "these", "those", "between", "btwn", "all"):
            continue  # "the 2 cones", "between 2 boxes": a count (issue 21), never "to"
        if nxt in units or not (_starts_object(nxt, lex) or lex.preposition((nxt,)) is not None
                                or nxt in ("left", "right", "front", "back", "where", "me", "us")):
            continue
        phrase, repl = hit
        out.append((" ".join(phrase), " ".join(repl)))
        ws.replace(i, len(phrase), repl)
    return out


def _word_class(word: str, lex: Lexicon) -> set[str]:
    """The classes a homophone's context names: determiner, noun (a word naming an object)."""
    out = set()
    if word in ("the", "a", "an", "your", "my", "that", "this", "each", "every", "any") or \
            {"DT", "PRP$"} & set(lex.tags(word)):
        out.add("determiner")
    if _is_object_word(word, lex):
        out.add("noun")
    return out


def _homophones(ws: _Words, lex: Lexicon, rules: _Rules) -> list[tuple[str, str]]:
    """Dictation's homophones where the typed word cannot stand ("go too the box", "the read
    box"): read as the word meant and reported as a correction. Anywhere else the word stays
    (and is refused as a word the lexicon lacks, SPEC 9.5)."""
    out = []
    for i in range(len(ws.items)):
        w = ws.words[i]
        for typed, read, before, after in rules.homophones:
            if w != typed:
                continue
            prev = ws.words[i - 1] if i > 0 else ""
            nxt = ws.words[i + 1] if i + 1 < len(ws.items) else ""
            if before and before not in _word_class(prev, lex):
                continue
            if after and after not in _word_class(nxt, lex):
                continue
            if not before and i == 0:
                continue
            out.append((typed, read))
            ws.replace(i, 1, (read,))
            break
    return out


def _part_thing(ws: _Words, lex: Lexicon, ignored: list) -> None:
    """"your claw thing", "the grabber thingy": "thing" after a robot part adds nothing (reported)."""
    for i in range(len(ws.items) - 1, 0, -1):
        if ws.words[i] in ("thing", "thingy", "thingie") and lex.robot_part(ws.words[i - 1]):
            ignored.append((ws.items[i][0], ws.typed(i, i + 1)))
            del ws.items[i]


def _self_corrections(ws: _Words, lex: Lexicon, rules: _Rules, ignored: list) -> None:
    """"the red box no wait the blue one" is the blue one: a correction marker between two noun
    phrases replaces the phrase before it (its noun carried into "one"); the replaced words are
    reported as ignored. Unclear (no noun phrase on either side): left alone, so the parser refuses."""
    i = 1
    while i < len(ws.items):
        marker = _first_at(ws, i, rules.self_corrections)
        if marker is None:
            i += 1
            continue
        j = i + len(marker)
        # the new phrase: a determiner / describing words ... up to its noun or "one"
        k = j
        while k < len(ws.items) and (ws.words[k] in ("the", "a", "an", "that", "this") or ws.words[k] in lex.colors
                                     or lex.adjective(ws.words[k]) is not None):
            k += 1
        new_head = ws.words[k] if k < len(ws.items) else ""
        if k == j and not _is_object_word(new_head, lex) or not (_is_object_word(new_head, lex) or new_head == "one"):
            i += 1
            continue
        # the old phrase: back from the marker over its noun and describing words to its determiner
        b = i - 1
        old_head = ws.words[b]
        if not _is_object_word(old_head, lex) and old_head != "one":
            i += 1
            continue
        a = b
        while a > 0 and (ws.words[a - 1] in ("the", "a", "an", "that", "this") or ws.words[a - 1] in lex.colors
                         or lex.adjective(ws.words[a - 1]) is not None):
            a -= 1
        if new_head == "one" and old_head != "one":
            ws.replace(k, 1, (old_head,))
        ignored.append((ws.items[a][0], ws.typed(a, j)))
        del ws.items[a:j]
        i = a + 1


def _skip_leading_goal_free(ws: _Words, lex: Lexicon, rules: _Rules, ignored: list[tuple[int, str]]) -> None:
    """Words with no goal that open the request (calls and address terms: "well", "sugar", "buddy")
    are skipped and reported, so that the framing after them ("could you") is framing again; a
    greeting ("hey there") is left to the courtesy rule."""
    leading = _by_first(_leading(rules, lex))
    k = 0
    while k < len(ws.items) - 1 and is_goal_free(ws.words[k], lex) and \
            not any(ws.at(k, p) for p in leading.get(ws.words[k], ()) if len(p) > 1):
        k += 1
    if k:
        ignored.append((ws.items[0][0], ws.typed(0, k)))
        del ws.items[:k]


def _skip_leading(ws: _Words, lex: Lexicon, rules: _Rules, i: int) -> int:
    """The first working token after framing and courtesy at position `i` (repeatedly)."""
    leading = _leading(rules, lex)
    changed = True
    while changed and i < len(ws.items):
        changed = False
        for phrase in _by_first(leading).get(ws.items[i][1], ()):
            n = len(phrase)
            if ws.at(i, phrase) and i + n < len(ws.items):
                nxt = ws.words[i + n]
                if phrase[-1] == "to" and "VB" not in lex.tags(nxt):
                    continue  # "to go to X", "you are going to touch X"; not "you are going to X"
                i += n
                changed = True
                break
    return i


_LEADING: dict[int, tuple] = {}


def _leading(rules: _Rules, lex: Lexicon) -> tuple[tuple[str, ...], ...]:
    """Framing and the lexicon's leading courtesy, longest first (once per rules and wording)."""
    w = lex.wording()
    got = _LEADING.get(id(rules))
    if got is None or got[0] is not rules or got[1] is not w:
        if len(_LEADING) > 16:
            _LEADING.clear()
        got = _LEADING[id(rules)] = (rules, w, tuple(sorted(set(rules.framing) | set(w.courtesy_leading),
                                                             key=len, reverse=True)))
    return got[2]


def _stage_lists(ws: _Words, lex: Lexicon, rules: _Rules) -> None:
    """SPEC 9.4 stage markers: a comma list whose last item follows "then" / "and finally" is one
    stage per item; "X, Y and Z in that order" likewise; "when you get there, Y" joins Y to the
    stage just named when Y keeps the robot there (face, touch, reach), else starts the next."""
    stage = lex.function_words("stage_adverbs")
    words = ws.words
    # "in that order" / "one after the other" at the end: every comma and "and" is "then"
    order_at = next((len(words) - len(p) for p in rules.in_order
                     if len(p) < len(words) and ws.at(len(words) - len(p), p)), None)
    if order_at is not None:
        del ws.items[order_at:]
        for i in range(len(ws.items) - 1, 0, -1):
            if ws.words[i] == "and" and ws.words[i + 1:i + 2] != ["then"]:
                ws.replace(i, 1, ("then",))
            elif ws.comma_at(i) and ws.words[i] not in stage and ws.words[i] != "and":
                ws.items.insert(i, (-1, "then"))
    else:
        boundaries = [i for i in range(1, len(ws.items)) if ws.comma_at(i)]
        # the last item after "then", "and then", "and finally" (with or without a comma before it)
        last = [i for i in range(1, len(ws.items)) if ws.words[i] in stage and ws.words[i - 1] != "and"
                or (ws.words[i] == "and" and ws.words[i + 1:i + 2] and ws.words[i + 1] in stage)]
        if last:
            for i in sorted((b for b in boundaries if b < last[-1] and ws.words[b] not in stage
                             and ws.words[b] != "and"), reverse=True):
                ws.items.insert(i, (-1, "then"))
    # "when / once you get there, Y"
    i = 0
    while i < len(ws.items):
        clause = _first_at(ws, i, rules.arrival)
        if clause is None or i == 0:
            i += 1
            continue
        nxt = ws.words[i + len(clause)] if i + len(clause) < len(ws.items) else ""
        meaning = lex.verb_meaning_in(nxt, ws.words[i + len(clause) + 1:i + len(clause) + 3]) if nxt else None
        joins = meaning in ("face", "touch", "approach") or nxt in ("turn", "look", "point")
        after_and = ws.words[i - 1] in ("and", "then")  # "X, and once you are there, Y": one "and"
        ws.replace(i, len(clause), (() if joins else ("then",)) if after_and else ("and",) if joins else ("then",))
        if after_and and not joins and ws.words[i - 1] == "then":
            del ws.items[i]
        i += 1


def _participles(ws: _Words, lex: Lexicon) -> None:
    """SPEC 9.4 trailing participles after a comma: ", facing X" / ", touching X" end the stage
    (read "and face X"); ", avoiding X" / ", staying near X" are a while-clause (path)."""
    subordinators = lex.function_words("subordinators")
    for i in range(len(ws.items) - 1, 0, -1):
        w = ws.words[i]
        base = lex.verb_base(w)
        if not base or base == w or ws.words[i - 1] in subordinators:
            continue
        meaning = lex.verb_meaning_in(base, ws.words[i + 1:i + 3])
        if meaning in ("face", "touch") and (ws.comma_at(i) or i + 1 < len(ws.items)):
            if ws.comma_at(i):
                ws.replace(i, 1, ("and", base))
        elif meaning in ("stay_away", "go") and ws.comma_at(i):
            ws.items.insert(i, (-1, "while"))


def _learner_order(ws: _Words, lex: Lexicon) -> None:
    """SPEC 9.4 learners' forms: a colour or size after the noun ("the box red", "table orange");
    "go X" for "go to X"."""
    sizes = {w for w, a in lex.size_adjectives().items() if a.degree == "positive"}
    i = 1
    while i < len(ws.items):
        w, prev = ws.words[i], ws.words[i - 1]
        nxt = ws.words[i + 1] if i + 1 < len(ws.items) else ""
        if (w in lex.colors or w in sizes) and lex.type_of_noun(prev) and not _is_object_word(nxt, lex) \
                and not (nxt in lex.colors or nxt in sizes):
            ws.items[i - 1], ws.items[i] = ws.items[i], ws.items[i - 1]
        i += 1
    for i in range(len(ws.items) - 1, -1, -1):
        if ws.words[i] != "go" or i + 1 >= len(ws.items):
            continue
        # "go the fridge", "go red box": a noun phrase naming an object follows (not "go yourself")
        k = i + 1
        while k < len(ws.items) and (ws.words[k] in ("the", "a", "an") or ws.words[k] in lex.colors
                                     or lex.adjective(ws.words[k]) is not None):
            k += 1
        if k < len(ws.items) and _is_object_word(ws.words[k], lex) and not lex.robot_part(ws.words[k]):
            ws.items.insert(i + 1, (-1, "to"))


_STAY = ("stay", "keep", "staying", "keeping", "remain", "remaining")


_ABOUT = ("about", "approximately", "approx", "roughly", "around", "some")


def _keep_distance(ws: _Words, lex: Lexicon, ignored: list) -> None:
    """SPEC 9.6: "stay D from X" (a path requirement) is proximity(base, X, path, inverted, D) only,
    never also its opposite (it replaces 8.1's band for "D from X" after stay / keep): read as
    "stay at least D from X"; "within D of" turned "at least" by the avoidance rewrites takes "from".
    "stay about D from X" is the same requirement (the band it would give otherwise was read as
    near X and at least D from X all along the path, a conflict): the hedge is reported ignored."""
    from drake_dcg.language.word_classes import distance_end

    units = lex.wording().units
    goal_free = goal_free_words(lex)
    for i in range(len(ws.items) - 3, -1, -1):
        w = ws.words
        if w[i] not in _STAY:
            continue
        k = i + 1
        while k < len(w) and w[k] in goal_free:  # "keep like 30cm from it": the filler is the parser's to skip
            k += 1
        has_least = w[k:k + 2] == ["at", "least"]
        if has_least:
            k += 2
        if not has_least and k < len(w) and w[k] in _ABOUT:
            end = distance_end(w, k + 1, units)
            if end is not None and end < len(w) and w[end] == "from":
                ignored.append((ws.items[k][0], ws.typed(k, k + 1)))
                del ws.items[k]
                w = ws.words
        # a distance: "0.5 m", "50cm", and in words, "a metre", "two feet", "a couple of metres"
        after = distance_end(w, k, units)
        if after is not None:
            if after < len(w) and w[after] == "of" and has_least:
                ws.replace(after, 1, ("from",))
            elif after < len(w) and w[after] == "from" and not has_least:
                ws.items[i + 1:i + 1] = [(-1, "at"), (-1, "least")]


