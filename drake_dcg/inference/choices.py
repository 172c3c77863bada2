"""What an answer to a question (SPEC 9.7) settles while the instruction is grounded again.

A question's options are the instruction grounded once per reading, with that reading fixed:
a noun phrase's object, a fronted object's side frame, one reading of the unknown words, or
where a place after "on S" attaches (to S or to the verb).
The grounding layers consult `current()` (a context variable, so nested and concurrent
groundings never see each other's choices): the DCG fixes a noun phrase whose words are a
chosen phrase to its object, inference.places takes the chosen frame, the front end's
spelling step keeps only the chosen reading, inference.manipulation_forms reads the chosen
attachment.
"""
from __future__ import annotations

import re
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, replace
from typing import Callable


@dataclass(frozen=True)
class Choices:
    """The readings fixed so far: (phrase, object) pairs, a side frame, a spelling reading,
    (place, attachment) pairs: "noun" (the place describes S) or "verb" (a second place)."""

    objects: tuple[tuple[str, str], ...] = ()
    frame: str | None = None
    spelling: tuple[tuple[str, str], ...] | None = None
    attachments: tuple[tuple[str, str], ...] = ()

    def attachment_for(self, place: str) -> str | None:
        return dict(self.attachments).get(_place_key(place))

    def with_attachment(self, place: str, reading: str) -> "Choices":
        key = _place_key(place)
        return replace(self, attachments=(*[(p, r) for p, r in self.attachments if p != key], (key, reading)))

    def reworded(self, reword: Callable[[str], str]) -> "Choices":
        """These choices for the instruction with words changed: each chosen phrase and place as
        `reword` changes the text (the front end grounds "the table" for "the wood table", SPEC
        9.5's name words: an answer about "on the wood table next to X" still holds there)."""
        return replace(self, objects=tuple((" ".join(reword(p).split()), n) for p, n in self.objects),
                       attachments=tuple((_place_key(reword(p)), r) for p, r in self.attachments))

    def object_for(self, phrase: str) -> str | None:
        return dict(self.objects).get(phrase.strip().lower())

    def with_object(self, phrase: str, name: str) -> "Choices":
        return replace(self, objects=(*[(p, n) for p, n in self.objects if p != phrase.strip().lower()],
                                      (phrase.strip().lower(), name)))


def _place_key(place: str) -> str:
    """A place phrase as typed or as spelled out: lower case, words only ("next to the tin." too)."""
    return " ".join(re.sub(r"[^\w' ]", " ", place.lower()).split())


_CURRENT: ContextVar[Choices] = ContextVar("drake_dcg_choices", default=Choices())


def current() -> Choices:
    return _CURRENT.get()


@contextmanager
def choosing(choices: Choices):
    """Ground inside this block with `choices` fixed."""
    token = _CURRENT.set(choices)
    try:
        yield choices
    finally:
        _CURRENT.reset(token)
