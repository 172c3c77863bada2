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


class AmbiguousAttachmentError(GroundingError):
    """A place after 'on S' that can describe S or be a second place of the verb ("put the cup on
    the counter next to the tin": on the counter that is next to the tin, or next to the tin on the
    counter it stands on; SPEC 9.7 asks). `place` is the whole place phrase, `surface` its "on S"
    part, `second` the place after it."""

    kind = "question"

    def __init__(self, place: str, surface: str, second: str):
        self.place, self.surface, self.second = place, surface, second
        on = surface.split(" ", 1)[1] if " " in surface else surface
        super().__init__(f"'{place}' can mean on {on} that is {second}, or {second} on its surface: say "
                         f"'{surface}' or '{second}'", place)

    def __reduce__(self):  # copied (a Drake AbstractValue holding its Question) and pickled whole
        return type(self), (self.place, self.surface, self.second), self.__dict__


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


class DroppedPlaceError(GroundingError):
    """A reading in which a describing place measured from the robot or a landmark ("on your
    right", "nearest the table") describes no object: it grounds to nothing there, so exiting 0
    would go to an object it never picked. The reading loses; a reading that attaches the place
    to its object says, when that fits nothing, which phrase it was (NoReferentError)."""

    def __init__(self, place: str, phrase: str):
        super().__init__(f"'{place}' describes no object in '{phrase}': say it right after the object it "
                         f"picks (e.g. \"the box {place}\"), or name the object", place)


class UnlearnedError(GroundingError):
    """A reading that uses what the model's training data never showed (a verb meaning, a word
    class, a place): its weights are zero there, so the model would ground the phrase as if the
    words were not said ("touch X" as near X). Refused, naming what it never learned."""

    def __init__(self, missing: list[tuple[str, str]]):
        self.missing = tuple(missing)
        said = "; ".join(f"{what} in '{phrase}'" for phrase, what in missing[:4])
        super().__init__(f"the model never learned {said}: its training data had no example of "
                         f"{'them' if len(missing) > 1 else 'it'}; train it on cases that show "
                         f"{'them' if len(missing) > 1 else 'it'}, or use another model", missing[0][0])


def describe_variable(v: dict) -> str:
    """An uncertain reading's variable as printed: "proximity(base, chair, path)", with its
    stated distance when it carries one ("proximity(base, chair, path, 1.25 m)")."""
    d = v.get("distance")
    return f"{v['relation']}({v['parent']}, {v['child']}, {v['window']}{'' if d is None else f', {d:g} m'})"


def _reading(u: dict) -> str:
    probs = ", ".join(f"{k} {p:.2f}" for k, p in sorted(u["values"].items(), key=lambda kv: -kv[1]))
    return f"'{u['phrase']}': {describe_variable(u['variable'])} {probs}"


class ManipulationError(GroundingError):
    """A SPEC 9.8 refusal; `kind` is SPEC 9.7's refusal kind (raised by inference.manipulation_language
    and the modules it reads places with)."""

    def __init__(self, kind: str, message: str, phrase: str | None = None):
        super().__init__(message, phrase)
        self.kind = kind
