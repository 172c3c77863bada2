"""Questions instead of refusals (SPEC 9.7): where several readings fit, ask which one.

Three refusals of the grounding layers name several readings: a phrase fitting several objects
(AmbiguousReferenceError), both frames of a fronted object's side (places.AmbiguousSideError),
corrections of unknown words that ground differently (SpellingChoiceError). `ask` catches them
and grounds the instruction again once per reading, with that reading fixed
(drake_dcg.inference.choices), so every option is the whole pipeline's answer for it:

- an option whose grounding is refused for a reason known before planning (not graspable,
  a conflict in its set, any other refusal) is left out, and the question says so; when one
  option remains it is the answer (its extra["left_out"] says what was left out and why);
- options with the same set are one;
- a reading that is itself ambiguous (a second phrase) is asked together: its options are the
  combinations;
- more than MAX_OPTIONS options is a refusal asking to narrow it down (TooManyReadingsError).

`Question.pick(answer)` takes a number ("2", "second") or a phrase ("the red one", "the one by
the table", "your left", "its own left"): the option whose words hold every content word of the
answer, when exactly one does (AnswerError otherwise, listing the options).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from typing import Any, Callable

from drake_dcg.inference.choices import Choices, choosing, current
from drake_dcg.inference.errors import AmbiguousReferenceError, CountMismatchError, GroundingError
from drake_dcg.inference.result import Grounding
from drake_dcg.language.errors import InstructionError, SpellingChoiceError
from drake_dcg.symbols import Constraint

MAX_OPTIONS = 8          # SPEC 9.7: at most this many options; more asks to narrow it down
MAX_DEPTH = 3            # ambiguous phrases asked together in one question
BY_LANDMARK_M = 1.5      # "the red box by the table": the nearest other object within this
RECORD_SCHEMA = 3        # the question and refusal records are SPEC 9.7's (schema 3)


def _asking_types() -> tuple[type, ...]:
    from drake_dcg.inference.places import AmbiguousSideError

    return (AmbiguousReferenceError, AmbiguousSideError, SpellingChoiceError)


def __getattr__(name: str):  # ASKING: the errors that name several readings (places loads late)
    if name == "ASKING":
        return _asking_types()
    raise AttributeError(name)


class QuestionPendingError(GroundingError):
    """A grounding that asks (SPEC 9.7) used where an answer is needed; the message asks it."""

    def __init__(self, question: "Question"):
        self.question = question
        self.options = tuple(o.constraints for o in question.options)  # each reading's set
        super().__init__(question.message(), question.phrase)


class AnswerError(InstructionError):
    """An answer that picks none of a question's options, or several (the options are listed)."""

    def __init__(self, answer: str, question: "Question", fits: tuple[int, ...] = ()):
        self.answer, self.question = answer, question
        self.options = tuple(o.constraints for o in question.options)
        why = (f"fits options {', '.join(str(k) for k in fits[:-1])} and {fits[-1]}" if len(fits) > 1
               else "picks none of the options")
        super().__init__(f"the answer '{answer}' {why}: {question.listing()}; answer with a number "
                         f"(1 to {len(question.options)}) or words of one option")


class TooManyReadingsError(GroundingError):
    """More than MAX_OPTIONS readings: too many to ask; the message says how to narrow it down."""


@dataclass(frozen=True)
class Option:
    """One reading: the words that describe it, its set and the whole grounding."""

    answer: str
    grounding: Grounding = field(compare=False, repr=False)
    words: frozenset[str] = frozenset()
    aliases: tuple[str, ...] = ()
    frame: str | None = None                        # a side question's frame: object | viewer
    where: tuple[float, float] | None = None        # an object option's position (x, y)

    @property
    def constraints(self) -> tuple[Constraint, ...]:
        return tuple(c for c, _ in self.grounding.constraints)

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"answer": self.answer, "constraints": [c.to_dict() for c in self.constraints]}
        if len(self.grounding.alternatives) >= 2:
            d["alternatives"] = [[c.to_dict() for c, _ in alt] for alt in self.grounding.alternatives]
        return d


@dataclass(frozen=True)
class Question:
    """SPEC 9.7's question: `text` asks, `options` are the readings (numbered from 1)."""

    text: str
    options: tuple[Option, ...]
    phrase: str = ""
    kind: str = "object"                          # object | side | spelling
    left_out: tuple[tuple[str, str], ...] = ()    # (reading, why it is not offered)
    error: BaseException | None = field(default=None, compare=False, repr=False)  # the refusal it replaces
    side: str | None = None                       # a side question's side (left | right)
    # the scene's other objects (their words, where they are): "the one closest to the table"
    places: tuple[tuple[frozenset[str], tuple[float, float]], ...] = field(default=(), compare=False, repr=False)

    def refuse(self):
        """Raise the refusal this question replaces (QuestionPendingError without one)."""
        if self.error is not None:
            self.error.question = self
            raise self.error
        raise QuestionPendingError(self)

    def listing(self) -> str:
        return ", ".join(f"{k} {o.answer}" for k, o in enumerate(self.options, 1))

    def message(self) -> str:
        out = self.text
        if self.left_out:
            out += " (" + "; ".join(f"left out: {a}: {why}" for a, why in self.left_out) + ")"
        return out

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"text": self.text, "options": [o.to_json() for o in self.options]}
        if self.left_out:
            d["left_out"] = [{"answer": a, "reason": why} for a, why in self.left_out]
        return d

    def pick(self, answer: str) -> Option:
        """The option `answer` names (a number or a phrase); AnswerError when none or several.

        In order: a number or ordinal ("2", "the second one", "the last"); an option's own words
        or name; for a side, the frame its words say ("your left", "its own right", "as you see
        it"); a position ("the one at 2, 1"); else the option whose words hold every content word
        of the answer ("the red one", "the one by the table", "the closer one")."""
        text = re.sub(r"\s+", " ", answer.strip().lower().strip(" .!?\"'"))
        text = re.sub(r"\b(left|right)[- ]hand(?: side)?\b", r"\1", text)  # "the left-hand one"
        n = len(self.options)
        number = _number(text, n)
        if number is not None:
            if 1 <= number <= n:
                return self.options[number - 1]
            raise AnswerError(answer, self)
        for o in self.options:
            if text in o.aliases or text == o.answer.lower():
                return o
        if self.kind == "side" and self.side in ("left", "right"):
            frame = _frame_of_answer(text, self.side)
            fits = tuple(k for k, o in enumerate(self.options, 1) if frame is not None and o.frame == frame)
            if len(fits) == 1:
                return self.options[fits[0] - 1]
        at = _position(text)
        if at is not None:
            fits = tuple(k for k, o in enumerate(self.options, 1)
                         if o.where is not None and math.hypot(o.where[0] - at[0], o.where[1] - at[1]) <= 0.3)
            if len(fits) == 1:
                return self.options[fits[0] - 1]
        content = [SYNONYMS.get(w, w) for w in _words(text) if w not in FILLER]
        if not content:
            raise AnswerError(answer, self)
        fits = tuple(k for k, o in enumerate(self.options, 1) if all(w in o.words for w in content))
        if len(fits) == 1:
            return self.options[fits[0] - 1]
        near = self._by_landmark(text)
        if near is not None:
            return near
        raise AnswerError(answer, self, fits)

    def _by_landmark(self, text: str) -> Option | None:
        """ "the one closest to the table", "the chair near the ball", "the one farthest from the
        sink": the option nearest (farthest) to the one object of the scene the words name, when
        it is clearly so (APART_M)."""
        words = [SYNONYMS.get(w, w) for w in _words(text)]
        if not self.places or not any(o.where for o in self.options) or not set(words) & LANDMARK_WORDS:
            return None
        far = bool(set(words) & FAR_WORDS)
        own = set().union(*(o.words for o in self.options)) - {w for _, p in self.places for w in _}
        named = [w for w in words if w not in FILLER and w not in LANDMARK_WORDS and w not in own]
        if not named:
            return None
        hits = {p for ws, p in self.places if all(w in ws for w in named)}
        if len(hits) != 1:
            return None
        (lx, ly), = hits
        ds = sorted(((math.hypot(o.where[0] - lx, o.where[1] - ly), k) for k, o in enumerate(self.options)
                     if o.where is not None), reverse=far)
        if len(ds) >= 2 and abs(ds[0][0] - ds[1][0]) >= APART_M:
            return self.options[ds[0][1]]
        return None


_VIEWER_CUE = re.compile(r"\b(?:your|yours|my|mine|viewer|from here|from where|from your|from my|as you see|"
                         r"as i see|as you look|as i look|as seen|as you are|the robot'?s)\b")
_OBJECT_CUE = re.compile(r"\b(?:its|it's|own|their|as it faces|as it sees|[a-z]+'s (?:own )?(?:left|right))\b")


def _frame_of_answer(text: str, side: str) -> str | None:
    """The frame an answer to "by the left of X, do you mean its own left or yours?" says:
    "your left" / "as you see it" -> viewer; "its own left", "the sink's left" -> object;
    "your right (as you face it)" -> object (the other side as the viewer faces it)."""
    other = {"left": "right", "right": "left"}[side]
    sides = set(re.findall(r"\b(left|right)\b", text))
    viewer = bool(_VIEWER_CUE.search(re.sub(r"\b[a-z]+'s (?:own )?(?:left|right)\b", "", text)))
    obj = bool(_OBJECT_CUE.search(text))
    if viewer and obj:
        return "object" if sides == {side, other} else None
    if viewer:
        if sides <= {side}:
            return "viewer"
        return "object" if sides == {other} else None
    if obj:
        return "object" if sides <= {side} else None
    return None


def _position(text: str) -> tuple[float, float] | None:
    """ "the one at (2.0, 1.0)", "2, 1": two numbers of an answer, as a position."""
    nums = re.findall(r"-?\d+(?:\.\d+)?", text)
    if len(nums) != 2:
        return None
    return float(nums[0]), float(nums[1])


ORDINALS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6, "seventh": 7,
            "eighth": 8, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8}
FILLER = frozenset("the a an one ones i mean meant it is that this please on by near next to at of as you see "
                   "look face facing option number no thing side yes ok okay go with want which from where are "
                   "in your you my me to the more than other away over there here from".split())


SYNONYMS = {"lefthand": "left", "righthand": "right", "bigger": "big", "larger": "big", "smaller": "small",
            "tiny": "small", "huge": "big", "grey": "gray", "nearby": "nearer"}


def _number(text: str, n: int) -> int | None:
    text = re.sub(r"\b(\d+)(?:st|nd|rd|th)\b", r"\1", text)
    words = [w for w in re.findall(r"[a-z0-9]+", text) if w not in ("the", "option", "number", "no", "one", "i",
                                                                      "mean", "meant", "want", "please", "pick",
                                                                      "choose", "take", "go", "with")
             or text.strip() == "one"]
    if len(words) != 1:
        return None
    w = words[0]
    if w.isdigit():
        return int(w)
    if w == "last":
        return n
    return ORDINALS.get(w)


def _words(text: str) -> list[str]:
    return re.findall(r"[a-z0-9]+", text.lower().replace("'s", ""))


# -- asking ----------------------------------------------------------------------------------

def ask(ground: Callable[[], Grounding], instruction: str, world, lex, answer: str | None = None) -> Grounding:
    """`ground()`'s grounding; where it raises because several readings fit, a Grounding whose
    `question` is set (or, with `answer`, the option it picks; one option left: that one)."""
    base = current()
    try:
        g = ground()
        if answer is None:
            return g
        return replace(g, extra={**(g.extra or {}), "unused_answer": answer})  # said, never silent
    except _asking_types() as e:
        if isinstance(e, CountMismatchError):
            raise
        error = e
    nested: list = []  # the further phrases asked together (their options are the combinations)
    found, left_out = _options(ground, base, error, world, lex, 0, instruction, nested)
    phrase, text_of = _asked(error, world, lex, instruction, nested)
    if not found:
        raise _none_can_be_done(phrase, left_out)
    question = Question(text_of(found), tuple(found), phrase, _kind(error), tuple(left_out), error,
                        getattr(error, "side", None), _places(world, error, lex))
    if len(found) == 1 or answer is not None:
        chosen = found[0] if len(found) == 1 else question.pick(answer)
        g = chosen.grounding
        extra = dict(g.extra or {})
        extra["answered"] = {"question": question.text, "answer": chosen.answer,
                             **({"given": answer} if answer is not None and len(found) > 1 else {})}
        if left_out:
            extra["left_out"] = [{"answer": a, "reason": why} for a, why in left_out]
        return replace(g, extra=extra)
    extra: dict[str, Any] = {"question": question.to_json()}
    for key in ("corrections", "ignored"):  # what the front end changed, the same in every option
        said = [(o.grounding.extra or {}).get(key) or [] for o in found]
        if said[0] and all(x == said[0] for x in said):
            extra[key] = said[0]
    return Grounding(instruction, (), (), None, None, 0.0, question=question, extra=extra)


LANDMARK_WORDS = frozenset({"by", "near", "next", "beside", "closest", "nearest", "closer", "nearer", "farthest",
                            "furthest", "farther", "further"})


def _places(world, error, lex) -> tuple:
    """The scene's objects other than an object question's candidates: (their words, position)."""
    if not isinstance(error, AmbiguousReferenceError):
        return ()
    out = []
    for o in world.objects:
        if o.name in error.candidates:
            continue
        words = {*_words(o.name), *_type_words(lex, o.type), *([o.color] if o.color else [])}
        out.append((frozenset(words), (float(o.pose[0]), float(o.pose[1]))))
    return tuple(out)


def _kind(error) -> str:
    if isinstance(error, SpellingChoiceError):
        return "spelling"
    return "object" if isinstance(error, AmbiguousReferenceError) else "side"


def _options(ground, base: Choices, error, world, lex, depth: int, said: str = "", nested=None):
    """([Option], [(reading, why left out)]) of `error`'s readings under the choices `base`."""
    readings = _readings(error, base, world, lex, said)
    if len(readings) > MAX_OPTIONS:
        raise _too_many(error, readings, world, lex, said)
    found: list[Option] = []
    left_out: list[tuple[str, str]] = []
    seen: dict[frozenset, int] = {}
    for choices, label, words, aliases, frame, where in readings:
        with choosing(choices):
            try:
                g = ground()
                subs = None
            except _asking_types() as e:
                if isinstance(e, CountMismatchError) or depth + 1 >= MAX_DEPTH or _same_reading(e, error):
                    left_out.append((label, _Reason(e)))
                    continue
                if nested is not None and not any(_same_reading(e, x) for x in nested):
                    nested.append(e)
                subs = _options(ground, choices, e, world, lex, depth + 1, said, nested)
            except ValueError as e:
                left_out.append((label, _Reason(e)))
                continue
        options = ([Option(label, g, words, aliases, frame, where)] if subs is None else
                   [Option(f"{label} and {o.answer}", o.grounding, words | o.words,
                           tuple(f"{a} {b}" for a in aliases for b in o.aliases), frame or o.frame)
                    for o in subs[0]])
        if subs is not None:
            left_out.extend((f"{label} and {a}", why) for a, why in subs[1])
        for o in options:
            if o.grounding.conflicts:
                groups = "; ".join(" and ".join(c.describe() for c in grp) for grp in o.grounding.conflicts)
                left_out.append((o.answer, f"{groups} cannot both hold"))
                continue
            key = frozenset(o.grounding.alternative_sets)
            if key in seen:  # the same set: one answer (its words answer for it too)
                k = seen[key]
                found[k] = replace(found[k], words=found[k].words | o.words, aliases=found[k].aliases + o.aliases)
                continue
            seen[key] = len(found)
            found.append(o)
        if len(found) > MAX_OPTIONS:
            raise _too_many(error, readings, world, lex, said)
    return found, left_out


def _same_reading(e, error) -> bool:
    """A nested refusal that asks the very question being asked: the choice did not take, so
    asking it again would never end (the reading is left out, its message kept)."""
    return type(e) is type(error) and getattr(e, "phrase", None) == getattr(error, "phrase", None) and \
        getattr(e, "candidates", None) == getattr(error, "candidates", None)


def _none_can_be_done(phrase: str, left_out) -> GroundingError:
    """Every reading refused before planning: one refusal naming each reading and its reason
    (the reasons' kind, when they share one, so a script still tells them apart)."""
    reasons = "; ".join(f"{a}: {why}" for a, why in left_out)
    error = GroundingError(f"'{phrase}' has {len(left_out)} readings and none can be done: {reasons}", phrase)
    kinds = {getattr(why, "kind", None) for _, why in left_out}
    if len(kinds) == 1 and None not in kinds:
        error.kind = kinds.pop()
    return error


class _Reason(str):
    """Why a reading is left out: the refusal's message, with its kind (SPEC 9.7's refusal kinds)."""

    kind: str | None

    def __new__(cls, error: BaseException):
        self = super().__new__(cls, str(error))
        self.kind = refusal_kind(error)
        return self


def _readings(error, base: Choices, world, lex, said: str = ""):
    """(choices, answer text, words, aliases, frame, position) of each reading `error` names."""
    out = []
    if isinstance(error, SpellingChoiceError):
        for corr, label in zip(error.readings, error.options):
            words = frozenset(w for _, r in corr for w in _words(r))
            aliases = tuple(a for _, r in corr for a in (r, f"'{r}'", f"the {r}", f"i meant {r}"))
            out.append((replace(base, spelling=tuple(corr)), label, words, aliases, None, None))
        return out
    if isinstance(error, AmbiguousReferenceError):
        names = tuple(error.candidates)
        noun = _head_noun(error.phrase or "", names, world, lex, said)
        for name in names:
            label, words = describe_object(world, name, names, lex, None if noun == "one" else noun,
                                           avoid=frozenset(n for _, n in base.objects))
            o = world.object(name)
            out.append((base.with_object(error.phrase or "", name), label, words,
                        (name.lower(), name.replace("_", " ").lower(), f"the {name.replace('_', ' ').lower()}"),
                        None, (float(o.pose[0]), float(o.pose[1]))))
        return out
    child, side = error.child, error.side
    other = {"left": "right", "right": "left"}[side]
    noun = typed_noun(world.object(child).type, f"{error.phrase or ''} {said}", world, child, lex)
    colour = world.object(child).color
    if colour and re.search(rf"\b{colour} {noun}\b", said.lower()):  # "the yellow chair's own left"
        noun = f"{colour} {noun}"
    own = f"the {noun}'s own {side}, which is your {other} as you face it"
    seen = f"your {side} as you look at it"
    own_words = frozenset({"own", "its", "their", "object", side, *_words(noun), *_words(child)})
    seen_words = frozenset({"your", "my", "viewer", "here", side})
    out.append((replace(base, frame="object"), own, own_words,
                (f"your {other}", f"your {other} as you face it", f"its own {side}", f"the {noun}'s own {side}",
                 f"its {side}", f"the {noun}'s {side}"), "object", None))
    out.append((replace(base, frame="viewer"), seen, seen_words,
                (f"your {side}", f"my {side}", "as you see it", "from here", "from where you are",
                 f"the {side} as you see it", f"{side} as you see it"), "viewer", None))
    return out


def _listed(found) -> str:
    """ "1 a, 2 b": options numbered; "1 a; 2 b" where an option holds a comma."""
    sep = "; " if any("," in o.answer.replace(", ", "") or ", " in _strip_xy(o.answer) for o in found) else ", "
    return sep.join(f"{k} {o.answer}" for k, o in enumerate(found, 1))


def _strip_xy(text: str) -> str:
    return re.sub(r"\(-?\d+\.\d, -?\d+\.\d\)", "", text)


def _side_phrase(said: str, side: str, noun: str) -> str | None:
    """The side phrase as the person typed it ("the left side of the yellow chair"), if it is there."""
    m = re.search(rf"\b(?:the )?{side}(?: hand)?(?: side)? of (?:the |a |your )?(?:[a-z]+ ){{0,3}}?{noun}\b",
                  said.lower())
    if m is None:
        return None
    text = m.group(0)
    return text if text.startswith("the ") else f"the {text}"


def _which(error, world, lex, said: str) -> str:
    """ "which table", "which side of the sink", "which reading of 'barl'": what a question asks."""
    if isinstance(error, SpellingChoiceError):
        return "which reading of " + " and ".join(f"'{t}'" for t in sorted({t for c in error.readings for t, _ in c}))
    if isinstance(error, AmbiguousReferenceError):
        return f"which {_head_noun(error.phrase or '', error.candidates, world, lex, said)}"
    noun = typed_noun(world.object(error.child).type, f"{error.phrase or ''} {said}", world, error.child, lex)
    return f"which {error.side} of the {noun}"


def _asked(error, world, lex, said: str = "", nested=()):
    """(the phrase asked about, text of the question given its options): asked as a person
    would ask it, in the person's words; several phrases asked together name each."""
    if nested:
        whats = [_which(e, world, lex, said) for e in (error, *nested)]
        what = ", ".join(whats[:-1]) + " and " + whats[-1]
        return error.phrase or "", lambda found: f"{what[0].upper()}{what[1:]} do you mean: {_listed(found)}?"
    if isinstance(error, SpellingChoiceError):
        typed = sorted({t for corr in error.readings for t, _ in corr})
        what = " and ".join(f"'{t}'" for t in typed)

        def spelling(found):
            # one typed word: its readings alone ("By 'barl', do you mean 1 'ball' or 2 'barrel'?")
            said = [re.sub(r"^'[^']*' as ", "", o.answer) if len(typed) == 1 else o.answer for o in found]
            if len(found) == 2:
                return f"By {what}, do you mean 1 {said[0]} or 2 {said[1]}?"
            return f"By {what}, do you mean: " + ", ".join(f"{k} {a}" for k, a in enumerate(said, 1)) + "?"
        return " ".join(typed), spelling
    if isinstance(error, AmbiguousReferenceError):
        phrase = error.phrase or ""
        noun = _head_noun(phrase, error.candidates, world, lex, said)
        return phrase, lambda found: f"Which {noun} do you mean: {_listed(found)}?"
    noun = typed_noun(world.object(error.child).type, f"{error.phrase or ''} {said}", world, error.child, lex)
    asked = _side_phrase(said, error.side, noun) or f"the {error.side} of the {noun}"
    return error.phrase, lambda found: (
        f"By '{asked}', do you mean 1 {found[0].answer}, or 2 {found[1].answer}?" if len(found) == 2 else
        f"By '{asked}', do you mean: {_listed(found)}?")


def _too_many(error, readings, world, lex, said: str = "") -> TooManyReadingsError:
    phrase, _ = _asked(error, world, lex, said)
    ways = ["place (e.g. \"the one by the table\" or \"the one on your left\")"]
    if isinstance(error, AmbiguousReferenceError):
        objs = [world.object(n) for n in error.candidates]
        if len({o.color for o in objs}) > 1:
            ways.insert(0, "colour (e.g. \"the " + objs[0].color + " one\")")
        if len({round(_area(o), 2) for o in objs}) > 1:
            ways.insert(-1, "size (\"the big one\", \"the small one\")")
    return TooManyReadingsError(f"'{phrase}' fits {len(readings)} readings, more than the {MAX_OPTIONS} a question "
                                f"offers: narrow it down by {', '.join(ways[:-1]) + ' or ' if len(ways) > 1 else ''}"
                                f"{ways[-1]}", phrase)


# -- describing objects ----------------------------------------------------------------------

# The word a question uses for a type: the lexicon's first word, except that in a scene with
# blocks "block" names them (SPEC 9.8; the lexicon files "block" under boxes for older scenes).
DISPLAY_NOUN = {"block": "block"}
NEAR_WORDS = frozenset({"closer", "closest", "nearer", "nearest"})
FAR_WORDS = frozenset({"farther", "farthest", "further", "furthest", "far"})
APART_M = 0.3            # nearer / farther, left / right only where the candidates differ this much


def _noun(world, name: str, lex) -> str:
    """The word for an object: its name's word where that is a word for its type ("counter" for
    white_counter), else the lexicon's first word for its type."""
    o = world.object(name)
    entry = (lex.types.get(o.type) if hasattr(lex, "types") else None)
    for w in _words(name):
        if w in (getattr(entry, "words", ()) or ()) and lex.type_of_noun(w) == o.type:
            return w
    if o.type in DISPLAY_NOUN:
        return DISPLAY_NOUN[o.type]
    entry = (lex.types.get(o.type) if hasattr(lex, "types") else None)
    words = list(getattr(entry, "words", ()) or ())
    return words[0] if words else o.type


def _type_words(lex, otype: str) -> set[str]:
    entry = lex.types.get(otype) if getattr(lex, "types", None) else None
    words = {w for t in (getattr(entry, "words", ()) or ()) for w in _words(t)} | {otype}
    return words | ({"block", "cube", "brick"} if otype == "block" else set())


def typed_noun(otype: str, said: str, world, name: str, lex) -> str:
    """The word the person used for objects of `otype` ("sofa", "block"), else the question's
    word for the type: a question asks in the person's words."""
    words = _type_words(lex, otype)
    for w in reversed(_words(said)):
        if w in words and (lex.type_of_noun(w) == otype or otype in DISPLAY_NOUN):
            return DISPLAY_NOUN.get(otype, w) if w == "brick" and "brick" not in said.split() else w
    return _noun(world, name, lex)


def _head_noun(phrase: str, names, world, lex, said: str = "") -> str:
    """The noun of "Which X do you mean": the candidates' type in the person's word, "one"
    when they are of several types ("the cup or the can")."""
    types = {world.object(n).type for n in names}
    if len(types) != 1:
        return "one"
    otype = next(iter(types))
    return typed_noun(otype, f"{phrase} {said}" if said else phrase, world, names[0], lex)


def _area(o) -> float:
    size = getattr(o, "size", None) or (0.0, 0.0)
    return float(size[0]) * float(size[1])


def _landmark_words(world, landmark, lex) -> tuple[str, set[str]]:
    """("the white counter", its words): the landmark's name word where it is a word for its
    type ("counter"), its colour where another object of its type shares the scene."""
    noun = next((w for w in _words(landmark.name) if w in _type_words(lex, landmark.type)
                 and lex.type_of_noun(w) == landmark.type), None) or _noun(world, landmark.name, lex)
    twins = [o for o in world.objects if o.type == landmark.type and o.name != landmark.name]
    colour = landmark.color if landmark.color and twins else None
    text = f"the {colour + ' ' if colour else ''}{noun}"
    words = {*_words(noun), *_words(landmark.name), landmark.type, *_type_words(lex, landmark.type)}
    if landmark.color:
        words.add(landmark.color)
    return text, words


def _bearing(world, x: float, y: float) -> float:
    """Degrees from the robot's heading at the start, positive to its left."""
    rx, ry = world.start_xy[:2]
    yaw = float((world.start_pose or world.robot_pose)[2])
    ang = math.atan2(y - float(ry), x - float(rx)) - yaw
    return math.degrees((ang + math.pi) % (2 * math.pi) - math.pi)


def _distance(world, x: float, y: float) -> float:
    rx, ry = world.start_xy[:2]
    return math.hypot(x - float(rx), y - float(ry))


def _compared(world, o, others) -> set[str]:
    """The words that set `o` apart from the other candidates as a person sees them: the
    nearer / farther one, the one more to the left / right (from the robot at the start)."""
    if not others:
        return set()
    x, y = float(o.pose[0]), float(o.pose[1])
    d = _distance(world, x, y)
    ds = [_distance(world, float(p.pose[0]), float(p.pose[1])) for p in others]
    words: set[str] = set()
    if d < min(ds) - APART_M:
        words |= NEAR_WORDS
    elif d > max(ds) + APART_M:
        words |= FAR_WORDS
    b = abs(_bearing(world, x, y))  # "the one in front of you": the one nearest straight ahead
    if b < 45 and all(abs(_bearing(world, float(p.pose[0]), float(p.pose[1]))) > b + 20 for p in others):
        words |= {"front", "ahead", "straight"}
    lat = _lateral(world, x, y)  # left / right as a person sees across the scene: the lateral offset
    lats = [_lateral(world, float(p.pose[0]), float(p.pose[1])) for p in others]
    if lat > max(lats) + APART_M:
        words |= {"left", "leftmost"}
    elif lat < min(lats) - APART_M:
        words |= {"right", "rightmost"}
    return words


def _lateral(world, x: float, y: float) -> float:
    """The point's offset to the robot's left at the start (metres; negative: to its right)."""
    rx, ry = world.start_xy[:2]
    yaw = float((world.start_pose or world.robot_pose)[2])
    return -(x - float(rx)) * math.sin(yaw) + (y - float(ry)) * math.cos(yaw)


def _prefix(world, name: str, among, lex, noun: str) -> tuple[list[str], set[str]]:
    """(["the", "big", "red", "box"], their words): size where the candidates of its type differ
    by it, colour, the noun."""
    o = world.object(name)
    twins = [world.object(n) for n in among if n != name and world.object(n).type == o.type]
    parts, words = ["the"], set()
    if twins and any(abs(_area(x) - _area(o)) > 1e-6 for x in twins):
        big = _area(o) > max(_area(x) for x in twins)
        small = _area(o) < min(_area(x) for x in twins)
        if big or small:
            parts.append("big" if big else "small")
            words |= {"big", "large", "bigger", "larger"} if big else {"small", "little", "smaller"}
    if o.color:
        parts.append(o.color)
        words.add(o.color)
    parts.append(noun)
    return parts, words


def _place_of(world, name: str, among, avoid=frozenset()):
    """How a candidate is placed for a person: ("on", its support), ("by", the nearest other
    object) when no other candidate shares it, else ("from", None): from the robot."""
    o = world.object(name)
    support = world.object(o.rests_on) if getattr(o, "rests_on", None) in world.names else None
    if support is not None and support.name not in among and not any(
            getattr(world.object(n), "rests_on", None) == support.name for n in among if n != name):
        return "on", support
    held = [x for x in world.objects if getattr(x, "rests_on", None) == name and x.name not in among
            and x.name not in avoid]
    if len(held) == 1 and not any(getattr(x, "rests_on", None) == n and x.type == held[0].type
                                  for x in world.objects for n in among if n != name):
        return "with", held[0]
    landmark = _landmark(world, o, (*among, *avoid))
    if landmark is not None and not any(_landmark(world, world.object(n), (*among, *avoid)) is landmark
                                        for n in among if n != name):
        return "by", landmark
    return "from", None


def describe_object(world, name: str, among, lex, noun: str | None = None,
                    avoid=frozenset()) -> tuple[str, frozenset[str]]:
    """("the red cup on the orange table (1.8, 0.3)", the words an answer may use for it):
    size where the candidates of its type differ by it, colour, where it rests or the nearest
    other object within BY_LANDMARK_M (when no other candidate shares it), else where it is from
    the robot; and its position. The words add what sets it apart as a person sees it (the
    nearer one, the left one)."""
    o = world.object(name)
    others = [world.object(n) for n in among if n != name]
    noun = noun or _noun(world, name, lex)  # the noun the question's phrase used, else its type's
    words = {*_words(name), *_words(noun), *_type_words(lex, o.type)}
    parts, said = _prefix(world, name, among, lex, noun)
    words |= said
    x, y = float(o.pose[0]), float(o.pose[1])
    how, landmark = _place_of(world, name, among, avoid)  # not by an object another answer chose
    if landmark is not None:
        text, lwords = _landmark_words(world, landmark, lex)
        parts.append(f"with {text} on it" if how == "with" else f"{how} {text}")
        words |= lwords | ({"on", "top"} if how == "on" else {"with"} if how == "with" else
                           {"by", "near", "next", "beside"})
    else:
        # told apart by position only from the candidates it would otherwise share its words with
        alike = [world.object(n) for n in among if n != name and _place_of(world, n, among, avoid)[0] == "from"
                 and _prefix(world, n, among, lex, noun)[0] == parts]
        where = _from_robot(world, x, y, alike)
        parts.append(where)
        words |= set(_words(where)) - {"of", "you", "your", "the", "to", "more", "away", "on", "than", "other"}
        words |= ({"front", "ahead"} if "ahead" in where else set()) | \
            ({"back", "behind"} if "behind" in where else set())
    if getattr(o, "rests_on", None) is None and any(getattr(x, "rests_on", None) for x in others):
        words |= {"floor", "ground"}  # "the one on the floor": the others rest on something
    compared = _compared(world, o, others)
    if "left" in compared or "right" in compared:  # "the left one" is the one more to the left
        words -= {"left", "right"}
    words |= compared
    return f"{' '.join(parts)} ({x:.1f}, {y:.1f})", frozenset(w for w in words if not w.isdigit())


def _landmark(world, o, among):
    """The nearest object not among the candidates, within BY_LANDMARK_M of `o`'s centre."""
    best, best_d = None, BY_LANDMARK_M
    for other in world.objects:
        if other.name in among or other.name == o.name or getattr(other, "rests_on", None) == o.name:
            continue  # what rests on it says "with ... on it" instead
        d = math.hypot(float(other.pose[0]) - float(o.pose[0]), float(other.pose[1]) - float(o.pose[1]))
        if d < best_d:
            best, best_d = other, d
    return best


def _from_robot(world, x: float, y: float, others=()) -> str:
    """Where a point is from the robot at the start, in words that set it apart from `others`
    where its side does not: "on your left", "nearer you", "farther away", "more to your left"."""
    ang = _bearing(world, x, y)
    if abs(ang) <= 3:
        side = "straight ahead of you"
    elif abs(ang) >= 177:
        side = "straight behind you"
    else:
        side = "on your left" if ang > 0 else "on your right"
    same = [p for p in others if _from_robot(world, float(p.pose[0]), float(p.pose[1])) == side]
    if not same:
        return side
    d = _distance(world, x, y)
    ds = [_distance(world, float(p.pose[0]), float(p.pose[1])) for p in same]
    if d < min(ds) - APART_M:
        return f"{side}, nearer you"
    if d > max(ds) + APART_M:
        return f"{side}, farther away"
    bs = [_bearing(world, float(p.pose[0]), float(p.pose[1])) for p in same]
    if ang > max(bs):
        return f"{side}, furthest to the left" if len(same) > 1 else f"{side}, left of the other"
    if ang < min(bs):
        return f"{side}, furthest to the right" if len(same) > 1 else f"{side}, right of the other"
    return side


# -- records ---------------------------------------------------------------------------------

def question_record(grounding: Grounding) -> dict[str, Any]:
    """SPEC 9.7's `--json` record of a question."""
    return {"schema_version": RECORD_SCHEMA, "instruction": grounding.instruction,
            "question": grounding.question.to_json()}


REFUSAL_KINDS = {
    "UnknownWordError": "unknown-word", "CannotDoError": "cannot-do", "QuestionError": "question",
    "NoReferentError": "no-referent", "UnresolvedReferenceError": "no-referent", "PairCountError": "two-objects",
    "AnswerError": "answer", "TooManyReadingsError": "too-many-readings", "QuestionPendingError": "question",
    "DroppedPhraseError": "dropped-phrase", "CountMismatchError": "count",
}


def refusal_kind(error: BaseException) -> str:
    """SPEC 9.7's refusal kind of an error: the cases' kinds where the class says it, else the
    class name in words ("UnparseableError" -> "unparseable")."""
    kind = getattr(error, "kind", None)
    if isinstance(kind, str) and kind:
        return kind
    for cls in type(error).__mro__:
        if cls.__name__ in REFUSAL_KINDS:
            return REFUSAL_KINDS[cls.__name__]
    name = type(error).__name__.removesuffix("Error") or "refused"
    return re.sub(r"(?<!^)(?=[A-Z])", "-", name).lower()


def refusal_record(instruction: str, error: BaseException) -> dict[str, Any]:
    """SPEC 9.7's `--json` record of a refusal that is not a question."""
    return {"schema_version": RECORD_SCHEMA, "instruction": instruction,
            "refused": {"kind": refusal_kind(error), "message": str(error)}}
