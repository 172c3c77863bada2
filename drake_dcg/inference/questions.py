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
        """The option `answer` names (a number or a phrase); AnswerError when none or several."""
        text = re.sub(r"\s+", " ", answer.strip().lower().strip(" .!?\"'"))
        n = len(self.options)
        number = _number(text, n)
        if number is not None:
            if 1 <= number <= n:
                return self.options[number - 1]
            raise AnswerError(answer, self)
        for o in self.options:
            if text in o.aliases or text == o.answer.lower():
                return o
        content = [w for w in _words(text) if w not in FILLER]
        if not content:
            raise AnswerError(answer, self)
        fits = tuple(k for k, o in enumerate(self.options, 1) if all(w in o.words for w in content))
        if len(fits) == 1:
            return self.options[fits[0] - 1]
        raise AnswerError(answer, self, fits)


ORDINALS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6, "seventh": 7,
            "eighth": 8, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8}
FILLER = frozenset("the a an one ones i mean meant it is that this please on by near next to at of as you see "
                   "look face facing option number no thing side yes ok okay go with want which from where are "
                   "in".split())


def _number(text: str, n: int) -> int | None:
    words = [w for w in re.findall(r"[a-z0-9]+", text) if w not in ("the", "option", "number", "no", "one")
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
    found, left_out = _options(ground, base, error, world, lex, 0)
    phrase, text_of = _asked(error, world, lex)
    if not found:
        reasons = "; ".join(f"{a}: {why}" for a, why in left_out)
        raise GroundingError(f"'{phrase}' has {len(left_out)} readings and none can be done: {reasons}", phrase)
    question = Question(text_of(found), tuple(found), phrase, _kind(error), tuple(left_out), error)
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


def _kind(error) -> str:
    if isinstance(error, SpellingChoiceError):
        return "spelling"
    return "object" if isinstance(error, AmbiguousReferenceError) else "side"


def _options(ground, base: Choices, error, world, lex, depth: int):
    """([Option], [(reading, why left out)]) of `error`'s readings under the choices `base`."""
    readings = _readings(error, base, world, lex)
    if len(readings) > MAX_OPTIONS:
        raise _too_many(error, readings, world, lex)
    found: list[Option] = []
    left_out: list[tuple[str, str]] = []
    seen: dict[frozenset, int] = {}
    for choices, label, words, aliases in readings:
        with choosing(choices):
            try:
                g = ground()
                subs = None
            except _asking_types() as e:
                if isinstance(e, CountMismatchError) or depth + 1 >= MAX_DEPTH:
                    left_out.append((label, str(e)))
                    continue
                subs = _options(ground, choices, e, world, lex, depth + 1)
            except ValueError as e:
                left_out.append((label, str(e)))
                continue
        options = ([Option(label, g, words, aliases)] if subs is None else
                   [Option(f"{label}, {o.answer}", o.grounding, words | o.words,
                           tuple(f"{a} {b}" for a in aliases for b in o.aliases)) for o in subs[0]])
        if subs is not None:
            left_out.extend((f"{label}, {a}", why) for a, why in subs[1])
        for o in options:
            if o.grounding.conflicts:
                groups = "; ".join(" / ".join(c.describe() for c in grp) for grp in o.grounding.conflicts)
                left_out.append((o.answer, f"its constraints cannot hold together ({groups})"))
                continue
            key = frozenset(o.grounding.alternative_sets)
            if key in seen:  # the same set: one answer (its words answer for it too)
                k = seen[key]
                found[k] = replace(found[k], words=found[k].words | o.words, aliases=found[k].aliases + o.aliases)
                continue
            seen[key] = len(found)
            found.append(o)
        if len(found) > MAX_OPTIONS:
            raise _too_many(error, readings, world, lex)
    return found, left_out


def _readings(error, base: Choices, world, lex):
    """(choices, answer text, words, aliases) of each reading `error` names."""
    out = []
    if isinstance(error, SpellingChoiceError):
        for corr, label in zip(error.readings, error.options):
            words = frozenset(w for _, r in corr for w in _words(r))
            aliases = tuple(a for _, r in corr for a in (r, f"'{r}'", f"the {r}"))
            out.append((replace(base, spelling=tuple(corr)), label, words, aliases))
        return out
    if isinstance(error, AmbiguousReferenceError):
        names = tuple(error.candidates)
        noun = _head_noun(error.phrase or "", names, world, lex)
        for name in names:
            label, words = describe_object(world, name, names, lex, None if noun == "one" else noun)
            out.append((base.with_object(error.phrase or "", name), label, words,
                        (name.lower(), name.replace("_", " ").lower())))
        return out
    child, side = error.child, error.side
    other = {"left": "right", "right": "left"}[side]
    noun = _noun(world, child, lex)
    own = f"the {noun}'s own {side}, which is your {other} as you face it"
    seen = f"your {side} as you look at it"
    own_words = frozenset({"own", "its", "their", "object", side, *_words(noun), *_words(child)})
    seen_words = frozenset({"your", "my", "viewer", "here", side})
    out.append((replace(base, frame="object"), own, own_words,
                (f"your {other}", f"your {other} as you face it", f"its own {side}", f"the {noun}'s own {side}",
                 f"its {side}", f"the {noun}'s {side}")))
    out.append((replace(base, frame="viewer"), seen, seen_words,
                (f"your {side}", f"my {side}", "as you see it", "from here", "from where you are",
                 f"the {side} as you see it", f"{side} as you see it")))
    return out


def _asked(error, world, lex):
    """(the phrase asked about, text of the question given its options)."""
    if isinstance(error, SpellingChoiceError):
        typed = sorted({t for corr in error.readings for t, _ in corr})
        what = " and ".join(f"'{t}'" for t in typed)
        return " ".join(typed), lambda found: (f"What do you mean by {what}: "
                                               + ", ".join(f"{k} {o.answer}" for k, o in enumerate(found, 1)) + "?")
    if isinstance(error, AmbiguousReferenceError):
        phrase = error.phrase or ""
        noun = _head_noun(phrase, error.candidates, world, lex)
        return phrase, lambda found: (f"Which {noun} do you mean: "
                                      + ", ".join(f"{k} {o.answer}" for k, o in enumerate(found, 1)) + "?")
    noun = _noun(world, error.child, lex)
    return error.phrase, lambda found: (f"Which {error.side} of the {noun} do you mean: "
                                        + ", ".join(f"{k} {o.answer}" for k, o in enumerate(found, 1)) + "?")


def _too_many(error, readings, world, lex) -> TooManyReadingsError:
    phrase, _ = _asked(error, world, lex)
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

def _noun(world, name: str, lex) -> str:
    o = world.object(name)
    entry = (lex.types.get(o.type) if hasattr(lex, "types") else None)
    words = list(getattr(entry, "words", ()) or ())
    return words[0] if words else o.type


def _head_noun(phrase: str, names, world, lex) -> str:
    types = {world.object(n).type for n in names}
    # the noun of the candidates' type, first ("the box to the left of the chair": box, not chair)
    for w in phrase.split():
        if lex.type_of_noun(w) in types:
            return w
    for w in reversed(phrase.split()):
        if lex.type_of_noun(w) not in (None, "*"):
            return w
    return _noun(world, names[0], lex) if len(types) == 1 else "one"


def _area(o) -> float:
    size = getattr(o, "size", None) or (0.0, 0.0)
    return float(size[0]) * float(size[1])


def describe_object(world, name: str, among, lex, noun: str | None = None) -> tuple[str, frozenset[str]]:
    """("the red box by the table (2.0, 1.0)", the words an answer may use for it): colour, size
    where the candidates differ by it, the nearest other object within BY_LANDMARK_M, where it is
    from the robot, and its position."""
    o = world.object(name)
    others = [world.object(n) for n in among if n != name]
    noun = noun or _noun(world, name, lex)  # the noun the question's phrase used, else its type's
    words = {*_words(name), *_words(noun), o.type}
    if getattr(lex, "types", None) and o.type in lex.types:
        words |= {w for t in lex.types[o.type].words for w in _words(t)}
    parts = ["the"]
    if others and any(abs(_area(x) - _area(o)) > 1e-6 for x in others):
        big = _area(o) > max(_area(x) for x in others)
        small = _area(o) < min(_area(x) for x in others)
        if big or small:
            parts.append("big" if big else "small")
            words |= {"big", "large", "bigger", "larger"} if big else {"small", "little", "smaller"}
    if o.color:
        parts.append(o.color)
        words.add(o.color)
    parts.append(noun)
    x, y = float(o.pose[0]), float(o.pose[1])
    landmark = _landmark(world, o, among)
    shared = landmark is not None and any(_landmark(world, world.object(n), among) is landmark
                                          for n in among if n != name)
    if landmark is not None and not shared:
        lnoun = _noun(world, landmark.name, lex)
        parts.append(f"by the {lnoun}")
        words |= {*_words(lnoun), *_words(landmark.name), landmark.type, "by", "near", "next"}
        if landmark.color:
            words.add(landmark.color)
    else:
        where = _from_robot(world, x, y)
        parts.append(where)
        words |= set(_words(where)) | ({"front", "ahead"} if "ahead" in where else set()) | \
            ({"back", "behind"} if "behind" in where else set())
    return f"{' '.join(parts)} ({x:.1f}, {y:.1f})", frozenset(w for w in words if not w.isdigit())


def _landmark(world, o, among):
    """The nearest object not among the candidates, within BY_LANDMARK_M of `o`'s centre."""
    best, best_d = None, BY_LANDMARK_M
    for other in world.objects:
        if other.name in among:
            continue
        d = math.hypot(float(other.pose[0]) - float(o.pose[0]), float(other.pose[1]) - float(o.pose[1]))
        if d < best_d:
            best, best_d = other, d
    return best


def _from_robot(world, x: float, y: float) -> str:
    rx, ry = world.start_xy[:2]
    yaw = float((world.start_pose or world.robot_pose)[2])
    ang = math.atan2(y - float(ry), x - float(rx)) - yaw
    ang = math.degrees((ang + math.pi) % (2 * math.pi) - math.pi)
    if abs(ang) <= 3:
        return "straight ahead of you"
    if abs(ang) >= 177:
        return "straight behind you"
    return "on your left" if ang > 0 else "on your right"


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
