"""Typed errors of the grounding models (all ValueError: bad input for the CLI's exit 2)."""
from __future__ import annotations


class GroundingError(ValueError):
    """An instruction that cannot be grounded in the given world; the message names the phrase."""

    def __init__(self, message: str, phrase: str | None = None):
        super().__init__(message)
        self.phrase = phrase


# What a user can do about a phrase that fits no object: the CLI's scene command lists the names.
NAME_AN_OBJECT = "name an object the scene has (`drake-dcg scene` lists what each object can be called)"


class NoReferentError(GroundingError):
    """A referring expression that fits no object of the scene (SPEC section 5: not guessed).

    The message ends with what the user can do (`say`): by default, name an object the scene has."""

    def __init__(self, message: str, phrase: str | None = None, say: str = NAME_AN_OBJECT):
        super().__init__(f"{message}: {say}" if say else message, phrase)


class AmbiguousReferenceError(GroundingError):
    """A referring expression that fits several objects equally well; `candidates` names them."""

    def __init__(self, message: str, phrase: str | None = None, candidates: tuple[str, ...] = ()):
        super().__init__(message, phrase)
        self.candidates = tuple(candidates)


class CountMismatchError(AmbiguousReferenceError):
    """A counted plural ("the two boxes") that fits another number of objects: not a choice
    between readings (SPEC 9.7 asks only when one phrase fits several objects)."""


class ExampleFormatError(ValueError):
    """A training example (JSON Lines) that does not follow inference.examples' format."""


class NotFittedError(ValueError):
    """A model used before `fit` (or `load`)."""


class NoGoalError(GroundingError):
    """An instruction whose best reading holds no explicit constraint, only the implicit
    collision ones (SPEC 8.4): running it would do nothing and report success, so it is
    refused. `uncertain` lists the readings the model was unsure of (phrase, variable and
    each value's probability), the likeliest places where a goal was missed."""

    def __init__(self, instruction: str, uncertain: list | tuple = ()):
        self.instruction, self.uncertain = instruction, tuple(uncertain)
        msg = (f'no goal understood in "{instruction}": no reading asks the robot to go, face, touch or keep '
               f'a distance from anything; name a goal, e.g. "go to the red box"')
        if self.uncertain:
            readings = "; ".join(_reading(u) for u in self.uncertain[:4])
            msg += f" (uncertain readings: {readings})"
        super().__init__(msg, instruction)


class LostPlaceError(GroundingError):
    """A reading whose verb phrase drops a side its own place phrase names ("stand in front of
    the counter, ..." grounded without the half-plane): exiting 0 with it would mean something
    else than what was said, so the reading loses; with no other reading the user hears which
    place was not understood and how to say it alone."""

    def __init__(self, place: str, verb_phrase: str):
        self.verb_phrase = verb_phrase
        super().__init__(f"'{place}' was not understood together with the other words of its goal: say the "
                         f"place on its own (e.g. \"go {place}\") and the rest as another goal, or rephrase", place)


def _reading(u: dict) -> str:
    v = u["variable"]
    probs = ", ".join(f"{k} {p:.2f}" for k, p in sorted(u["values"].items(), key=lambda kv: -kv[1]))
    return f"'{u['phrase']}': {v['relation']}({v['parent']}, {v['child']}, {v['window']}) {probs}"
