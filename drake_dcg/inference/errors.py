"""Typed errors of the grounding models (all ValueError: bad input for the CLI's exit 2)."""
from __future__ import annotations


class GroundingError(ValueError):
    """An instruction that cannot be grounded in the given world; the message names the phrase."""

    def __init__(self, message: str, phrase: str | None = None):
        super().__init__(message)
        self.phrase = phrase


class NoReferentError(GroundingError):
    """A referring expression that fits no object of the scene (SPEC section 5: not guessed)."""


class AmbiguousReferenceError(GroundingError):
    """A referring expression that fits several objects equally well; `candidates` names them."""

    def __init__(self, message: str, phrase: str | None = None, candidates: tuple[str, ...] = ()):
        super().__init__(message, phrase)
        self.candidates = tuple(candidates)


class ExampleFormatError(ValueError):
    """A training example (JSON Lines) that does not follow inference.examples' format."""


class NotFittedError(ValueError):
    """A model used before `fit` (or `load`)."""
