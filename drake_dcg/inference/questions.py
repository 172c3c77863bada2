"""Questions instead of refusals (SPEC 9.7): where several readings fit, ask which one.

Four refusals of the grounding layers name several readings: a phrase fitting several objects
(AmbiguousReferenceError), both frames of a fronted object's side (places.AmbiguousSideError),
corrections of unknown words that ground differently (SpellingChoiceError), a place after
"on S" that can describe S or be the verb's second place (AmbiguousAttachmentError: "put the
cup on the counter next to the tin" is next to the tin, on the surface it stands on, or
anywhere on the counter that is next to the tin). `ask` catches them
and grounds the instruction again once per reading, with that reading fixed
(drake_dcg.inference.choices), so every option is the whole pipeline's answer for it:

- an option whose grounding is refused for a reason known before planning (not graspable,
  a conflict in its set, any other refusal) is left out, and the question says so; when one
  option remains it is the answer (its extra["left_out"] says what was left out and why);
- options with the same set are one;
- a reading that is itself ambiguous (a second phrase) is asked together: its options are the
  combinations;
- more than MAX_OPTIONS options is a refusal asking to narrow it down (TooManyReadingsError).

Options name their objects as drake_dcg.inference.describing says; `Question.pick(answer)`
reads a number ("2", "second") or a phrase ("the red one", "the one by the table", "your left",
"its own left") as drake_dcg.inference.answers says (AnswerError when it picks none or several,
listing the options). The question's text asks in the person's words ("By 'the left of the
sofa', do you mean 1 ..., or 2 ...?").
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from typing import Any, Callable

from drake_dcg.inference.answers import (FILLER, SYNONYMS, by_landmark, frame_of_answer, normalised, number_of,
                                        position_of)
from drake_dcg.inference.choices import Choices, choosing, current
from drake_dcg.inference.describing import describe_object, footprint_area, head_noun, places, typed_noun, words_of
from drake_dcg.inference.errors import (AmbiguousAttachmentError, AmbiguousReferenceError, CountMismatchError,
                                        GroundingError)
from drake_dcg.inference.result import Grounding
from drake_dcg.language.errors import InstructionError, SpellingChoiceError, UnknownWordError
from drake_dcg.symbols import Constraint

# words around an answer that say nothing of which option ("i mean ...", "... please", "... is fine")
_FRAMING = re.compile(r"^(?:(?:yes|no|ok|okay|sorry|i mean|i meant|i want|i'd like|go with|make it)[, ]+)+|"
                      r"(?:[, ]+(?:please|thanks|thank you|is fine|is ok|is okay|will do))+$")
# a confirm question's (inference.confirm) answers: words that take its one option ("yes please",
# "ok do it"), when one of them affirms, or refuse it ("no")
_AFFIRM = frozenset({"yes", "y", "yeah", "yep", "yup", "ok", "okay", "sure", "correct", "right", "exactly", "yess"})
_YES_WORDS = _AFFIRM | frozenset({"please", "thanks", "thank", "you", "do", "it", "go", "ahead", "that's", "thats",
                                  "that", "is", "fine", "one", "the", "mean", "i", "meant", "sir", "mate", "hun"})
_NO = frozenset({"no", "n", "nope", "nah", "no thanks", "wrong", "not that", "no thank you"})
MAX_OPTIONS = 8          # SPEC 9.7: at most this many options; more asks to narrow it down
MAX_DEPTH = 3            # ambiguous phrases asked together in one question
RECORD_SCHEMA = 3        # the question and refusal records are SPEC 9.7's (schema 3)


def _asking_types() -> tuple[type, ...]:
    from drake_dcg.inference.places import AmbiguousSideError

    return (AmbiguousReferenceError, AmbiguousSideError, SpellingChoiceError, AmbiguousAttachmentError)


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
    reading: str | None = None                      # an attachment question's reading: verb | noun
    dropped: tuple[str, ...] = ()                   # a confirm question's: the parts it leaves out

    @property
    def constraints(self) -> tuple[Constraint, ...]:
        return tuple(c for c, _ in self.grounding.constraints)

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"answer": self.answer, "constraints": [c.to_dict() for c in self.constraints]}
        if len(self.grounding.alternatives) >= 2:
            d["alternatives"] = [[c.to_dict() for c, _ in alt] for alt in self.grounding.alternatives]
        if self.dropped:
            d["dropped"] = list(self.dropped)
        return d


@dataclass(frozen=True)
class Question:
    """SPEC 9.7's question: `text` asks, `options` are the readings (numbered from 1)."""

    text: str
    options: tuple[Option, ...]
    phrase: str = ""
    kind: str = "object"                          # object | side | spelling | attachment | confirm
    left_out: tuple[tuple[str, str], ...] = ()    # (reading, why it is not offered)
    error: BaseException | None = field(default=None, compare=False, repr=False)  # the refusal it replaces
    side: str | None = None                       # a side question's side (left | right)
    # the scene's other objects (their words, where they are): "the one closest to the table"
    places: tuple[tuple[frozenset[str], tuple[float, float]], ...] = field(default=(), compare=False, repr=False)
    unknown: tuple[str, ...] = ()                 # a confirm question's: every unknown word it names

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
        if self.kind == "confirm":  # inference.confirm: the refusal it replaces, said in full
            d["kind"] = "confirm"
            d["unknown"] = list(self.unknown)
            d["refused"] = {"kind": refusal_kind(self.error), "message": str(self.error)}
        if self.left_out:
            d["left_out"] = [{"answer": a, "reason": why} for a, why in self.left_out]
        return d

    def pick(self, answer: str) -> Option:
        """The option `answer` names (a number or a phrase); AnswerError when none or several.

        In order: a number or ordinal ("2", "the second one", "the last"); an option's own words
        or name; for a side, the frame its words say ("your left", "its own right", "as you see
        it"); a position ("the one at 2, 1"); else the option whose words hold every content word
        of the answer ("the red one", "the one by the table", "the closer one")."""
        text = normalised(answer)
        n = len(self.options)
        said = set(re.findall(r"[a-z']+", text))
        if self.kind == "confirm" and n == 1 and said & _AFFIRM and said <= _YES_WORDS:
            return self.options[0]  # "yes" to the one reading offered (inference.confirm)
        if self.kind == "confirm" and text in _NO:
            raise AnswerError(answer, self)
        number = number_of(text, n)
        if number is not None:
            if 1 <= number <= n:
                return self.options[number - 1]
            raise AnswerError(answer, self)
        core = _FRAMING.sub("", text).strip()  # "i mean next to it", "on the counter please"
        for o in self.options:
            if text in o.aliases or text == o.answer.lower() or core in o.aliases:
                return o
        if self.kind == "side" and self.side in ("left", "right"):
            frame = frame_of_answer(text, self.side)
            fits = tuple(k for k, o in enumerate(self.options, 1) if frame is not None and o.frame == frame)
            if len(fits) == 1:
                return self.options[fits[0] - 1]
        at = position_of(text)
        if at is not None:
            fits = tuple(k for k, o in enumerate(self.options, 1)
                         if o.where is not None and math.hypot(o.where[0] - at[0], o.where[1] - at[1]) <= 0.3)
            if len(fits) == 1:
                return self.options[fits[0] - 1]
        content = [SYNONYMS.get(w, w) for w in words_of(text) if w not in FILLER]
        if not content:
            raise AnswerError(answer, self)
        fits = tuple(k for k, o in enumerate(self.options, 1) if all(w in o.words for w in content))
        if len(fits) == 1:
            return self.options[fits[0] - 1]
        near = by_landmark(self.options, self.places, text)
        if near is not None:
            return self.options[near]
        raise AnswerError(answer, self, fits)


# -- asking ----------------------------------------------------------------------------------

def ask(ground: Callable[[], Grounding], instruction: str, world, lex, answer: str | None = None,
        unknown: Callable[[UnknownWordError], Grounding | None] | None = None) -> Grounding:
    """`ground()`'s grounding; where it raises because several readings fit, a Grounding whose
    `question` is set (or, with `answer`, the option it picks; one option left: that one).

    `unknown(error)`: the front end's reading of words the lexicon lacks (SPEC 9.5's name words:
    "wood" of wood_table), or None. A question can be raised before the words are read ("on the
    wood table next to the cup" is asked from its words); each option is then grounded with that
    reading too, under the option's choices, so it is the same reading the instruction gets
    alone, and reported the same way."""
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
    if unknown is not None:
        ground = _reading_unknown_words(ground, unknown)
    found, left_out = _options(ground, base, error, world, lex, 0, instruction, nested)
    phrase, text_of = _asked(error, world, lex, instruction, nested)
    if not found:
        raise _none_can_be_done(phrase, left_out)
    question = Question(text_of(found), tuple(found), phrase, _kind(error), tuple(left_out), error,
                        getattr(error, "side", None),
                        places(world, error.candidates, lex) if isinstance(error, AmbiguousReferenceError) else ())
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
    for key in ("corrections", "ignored", "by_name"):  # what the front end changed, the same in every option
        said = [(o.grounding.extra or {}).get(key) or [] for o in found]
        if said[0] and all(x == said[0] for x in said):
            extra[key] = said[0]
    return Grounding(instruction, (), (), None, None, 0.0, question=question, extra=extra)


def _reading_unknown_words(ground, unknown):
    """`ground` that, where words the lexicon lacks refuse it, gives `unknown`'s reading of them
    (under the choices then in force); the refusal stands where that reading gives none."""
    def grounded() -> Grounding:
        try:
            return ground()
        except UnknownWordError as e:
            g = unknown(e)
            if g is None:
                raise
            return g
    return grounded


def _kind(error) -> str:
    if isinstance(error, SpellingChoiceError):
        return "spelling"
    if isinstance(error, AmbiguousAttachmentError):
        return "attachment"
    return "object" if isinstance(error, AmbiguousReferenceError) else "side"


def _options(ground, base: Choices, error, world, lex, depth: int, said: str = "", nested=None):
    """([Option], [(reading, why left out)]) of `error`'s readings under the choices `base`."""
    readings = _readings(error, base, world, lex, said)
    if len(readings) > MAX_OPTIONS:
        raise _too_many(error, readings, world, lex, said)
    found: list[Option] = []
    left_out: list[tuple[str, str]] = []
    seen: dict[frozenset, int] = {}
    for choices, label, words, aliases, frame, where, reading in readings:
        with choosing(choices):
            try:
                g = ground()
                subs = None
            except _asking_types() as e:
                if isinstance(e, CountMismatchError) or depth + 1 >= MAX_DEPTH or _same_reading(e, error):
                    left_out.append((label, _Reason(e)))
                    continue
                added = nested is not None and not any(_same_reading(e, x) for x in nested)
                if added:
                    nested.append(e)
                subs = _options(ground, choices, e, world, lex, depth + 1, said, nested)
                if isinstance(error, AmbiguousAttachmentError) and len(subs[0]) == 1:
                    # one object left of the nested phrase ("next to the block": the blue one; the
                    # yellow one is on the floor): the reading is that one, the left-out ones said
                    if added:
                        nested.remove(e)
                    (only,), gone = subs
                    g, subs, words = only.grounding, None, words | only.words
                    left_out.extend((f"{label} ({a})", why) for a, why in gone)
            except ValueError as e:
                left_out.append((label, _Reason(e)))
                continue
        options = ([Option(label, g, words, aliases, frame, where, reading)] if subs is None else
                   [Option(f"{label} and {o.answer}", o.grounding, words | o.words,
                           tuple(f"{a} {b}" for a in aliases for b in o.aliases), frame or o.frame,
                           reading=reading or o.reading)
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
    if len(left_out) > 1 and len({str(why) for _, why in left_out}) == 1:  # one reason for all: said once
        reasons = f"{' and '.join(a for a, _ in left_out)}: {left_out[0][1]}"
    else:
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
    """(choices, answer text, words, aliases, frame, position, attachment) of each reading `error` names."""
    out = []
    if isinstance(error, AmbiguousAttachmentError):
        return _attachment_readings(error, base)
    if isinstance(error, SpellingChoiceError):
        for corr, label in zip(error.readings, error.options):
            words = frozenset(w for _, r in corr for w in words_of(r))
            aliases = tuple(a for _, r in corr for a in (r, f"'{r}'", f"the {r}", f"i meant {r}"))
            out.append((replace(base, spelling=tuple(corr)), label, words, aliases, None, None, None))
        return out
    if isinstance(error, AmbiguousReferenceError):
        names = tuple(error.candidates)
        noun = head_noun(error.phrase or "", names, world, lex, said)
        for name in names:
            label, words = describe_object(world, name, names, lex, None if noun == "one" else noun,
                                           avoid=frozenset(n for _, n in base.objects))
            o = world.object(name)
            out.append((base.with_object(error.phrase or "", name), label, words,
                        (name.lower(), name.replace("_", " ").lower(), f"the {name.replace('_', ' ').lower()}"),
                        None, (float(o.pose[0]), float(o.pose[1])), None))
        return out
    child, side = error.child, error.side
    other = {"left": "right", "right": "left"}[side]
    noun = typed_noun(world.object(child).type, f"{error.phrase or ''} {said}", world, child, lex)
    colour = world.object(child).color
    if colour and re.search(rf"\b{colour} {noun}\b", said.lower()):  # "the yellow chair's own left"
        noun = f"{colour} {noun}"
    own = f"the {noun}'s own {side}, which is your {other} as you face it"
    seen = f"your {side} as you look at it"
    own_words = frozenset({"own", "its", "their", "object", side, *words_of(noun), *words_of(child)})
    seen_words = frozenset({"your", "my", "viewer", "here", side})
    out.append((replace(base, frame="object"), own, own_words,
                (f"your {other}", f"your {other} as you face it", f"its own {side}", f"the {noun}'s own {side}",
                 f"its {side}", f"the {noun}'s {side}"), "object", None, None))
    out.append((replace(base, frame="viewer"), seen, seen_words,
                (f"your {side}", f"my {side}", "as you see it", "from here", "from where you are",
                 f"the {side} as you see it", f"{side} as you see it"), "viewer", None, None))
    return out


# the object phrase a second place ends with ("the tin" of "to the left of the tin", "it")
_TARGET = re.compile(r"\b(?:the|a|an|that|this|it|them)\b(?!.*\b(?:the|a|an|that|this|it|them)\b).*$")


def _attachment_readings(error: AmbiguousAttachmentError, base: Choices):
    """The verb's reading (the second place, on the surface Y stands on: SPEC 9.8's unwritten on())
    and the noun's (anywhere on the S that the second place describes), each with the words a
    person answers with ("next to the tin", "beside it" / "on the counter", "anywhere on it")."""
    second, surface = error.second, error.surface
    m = _TARGET.search(second)
    target = m.group(0) if m else second
    prep = second[:len(second) - len(target)].strip() or second.split(" ", 1)[0]
    on_s = surface.split(" ", 1)[1] if " " in surface else surface
    verb_words = frozenset({*words_of(second), "just", "only", "beside", "close", "place", "surface", "stands",
                            "right"})
    noun_words = frozenset({*words_of(surface), "anywhere", "just", "only", "itself", "whole"})
    verb_aliases = tuple(dict.fromkeys((second, f"just {second}", f"{prep} it", f"{prep} {target}", f"put it {second}",
                                        f"right {second}", "next to it", "beside it", "by it", "near it",
                                        "the second place", "the place after it")))
    noun_aliases = tuple(dict.fromkeys((surface, on_s, f"just {surface}", f"anywhere {surface}", "anywhere on it",
                                        f"{surface} {second}", f"{on_s} {second}", f"{on_s} that is {second}",
                                        f"{surface} that is {second}")))
    return [(base.with_attachment(error.place, "verb"), f"{second}, on the surface {target} stands on", verb_words,
             verb_aliases, None, None, "verb"),
            (base.with_attachment(error.place, "noun"), f"anywhere on {on_s} that is {second}", noun_words,
             noun_aliases, None, None, "noun")]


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
    if isinstance(error, AmbiguousAttachmentError):
        return f"which reading of '{error.place}'"
    if isinstance(error, AmbiguousReferenceError):
        return f"which {head_noun(error.phrase or '', error.candidates, world, lex, said)}"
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
    if isinstance(error, AmbiguousAttachmentError):
        return error.place, lambda found: (
            f"By '{error.place}', do you mean 1 {found[0].answer}, or 2 {found[1].answer}?" if len(found) == 2 else
            f"By '{error.place}', do you mean: {_listed(found)}?")
    if isinstance(error, AmbiguousReferenceError):
        phrase = error.phrase or ""
        noun = head_noun(phrase, error.candidates, world, lex, said)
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
        if len({round(footprint_area(o), 2) for o in objs}) > 1:
            ways.insert(-1, "size (\"the big one\", \"the small one\")")
    return TooManyReadingsError(f"'{phrase}' fits {len(readings)} readings, more than the {MAX_OPTIONS} a question "
                                f"offers: narrow it down by {', '.join(ways[:-1]) + ' or ' if len(ways) > 1 else ''}"
                                f"{ways[-1]}", phrase)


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
