"""A conversation with the robot, turn by turn (SPEC 9.7): questions, answers and memory.

`Dialogue(model).turn(text, world)` reads one line of a person talking to the robot:

- an instruction is understood (drake_dcg.inference.front_end.understand); where several
  readings fit, the turn is a question and the dialogue waits for its answer;
- while a question waits, a line is first read as its answer ("2", "the red one", "your left");
  a line that answers nothing but is an instruction of its own drops the question and is
  understood instead; "never mind" drops the question;
- "it", "that one", "that" refer to the last turn's object when the instruction itself names
  none before them; "the other one" (or "the other X") to the one other object of that type;
- "again" repeats the last instruction (with its answer), from where the robot is now;
- "go back" returns to where the last motion started (`Turn.start_pose`: the planner's `start`).

The memory is what the turns leave: the last instruction as understood, the choices that
settled it, its objects, and the robot's pose when it began (`motion_started`, which a caller
that executes the turns updates with `moved`).
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import Any

from drake_dcg.inference.choices import Choices, choosing
from drake_dcg.inference.result import Grounding
from drake_dcg.symbols import START

NEVER_MIND = re.compile(r"^(?:never ?mind|nevermind|forget it|cancel|skip it|no matter)$")
AGAIN = re.compile(r"^(?:(?:do (?:it|that) )?again|repeat(?: that| it)?|once more|one more time|same again)$")
GO_BACK = re.compile(r"^(?:go back|get back|come back|back|return|go back to where you were)$")
_IT = re.compile(r"\b(?:that one|this one|it|that)\b")
_OTHER = re.compile(r"\bthe other (one|[a-z]+)\b")


@dataclass(frozen=True)
class Turn:
    """What one line did: `kind` is grounding, question, dropped or said (a message only)."""

    kind: str
    text: str
    grounding: Grounding | None = None
    message: str = ""
    start_pose: tuple[float, float, float] | None = None  # "go back": the pose to return to
    read_as: str = ""                                     # the instruction as understood

    @property
    def question(self):
        return self.grounding.question if self.grounding is not None else None


@dataclass
class Dialogue:
    """The memory of one conversation (module docstring)."""

    model: Any
    pending: tuple[str, Choices, Grounding] | None = None
    last: tuple[str, Choices, str | None] | None = None   # (instruction read, choices, answer)
    objects: tuple[str, ...] = ()
    motion_started: tuple[float, float, float] | None = None
    history: list[str] = field(default_factory=list)

    def turn(self, text: str, world) -> Turn:
        """Read one line in `world` (the robot where it is now); ValueErrors are bad input."""
        from drake_dcg.inference.front_end import understand
        from drake_dcg.inference.questions import AnswerError

        said = re.sub(r"\s+", " ", text.strip().lower()).strip(" .!?")
        self.history.append(text)
        if NEVER_MIND.match(said):
            if self.pending is None:
                return Turn("said", text, message="nothing to drop: no question is waiting")
            asked = self.pending[0]
            self.pending = None
            return Turn("dropped", text, message=f"dropped the question about \"{asked}\"")
        if self.pending is not None:
            instruction, choices, _ = self.pending
            try:
                with choosing(choices):
                    g = understand(self.model, instruction, world, answer=text)
            except AnswerError as answer_error:
                if not _verb_first(said, self.model):  # "the blue one": an answer, however wrong
                    raise
                try:  # a new instruction instead of an answer drops the question
                    turn = self._instruction(text, said, world)
                except ValueError as instruction_error:
                    # neither: an answer that fits several options says so; else the line's own problem
                    raise (answer_error if _fits_several(answer_error) or len(said.split()) <= 3
                           else instruction_error) from None
                self.pending = None
                return replace(turn, message=f"(the question about \"{instruction}\" is dropped) {turn.message}".strip())
            self.pending = None
            return self._done(instruction, choices, text, g, world)
        if AGAIN.match(said):
            if self.last is None:
                return Turn("said", text, message="nothing to repeat yet: give an instruction first")
            instruction, choices, answer = self.last
            with choosing(choices):
                g = understand(self.model, instruction, world, answer=answer)
            return self._done(instruction, choices, answer, g, world)
        if GO_BACK.match(said):
            if self.motion_started is None:
                return Turn("said", text, message="nothing to go back from: no motion has been asked yet")
            start = self.motion_started
            back = replace(world, start_pose=tuple(start))
            g = understand(self.model, "go back to where you started", back)
            self.motion_started = tuple(world.start_pose or world.robot_pose)
            return Turn("grounding", text, g, start_pose=tuple(start), read_as="go back to where you started",
                        message=f"going back to ({start[0]:.2f}, {start[1]:.2f}), where the last motion started")
        return self._instruction(text, said, world)

    def moved(self, start_pose) -> None:
        """The last turn's motion was executed from `start_pose` (where "go back" returns)."""
        self.motion_started = tuple(start_pose)

    # -- instructions -------------------------------------------------------------------------

    def _instruction(self, text: str, said: str, world) -> Turn:
        from drake_dcg.inference.front_end import understand

        asked = None
        try:
            with choosing(Choices()):
                g = understand(self.model, text, world)
            if g.question is None or not self.objects or not _OTHER.search(said):
                return self._done(text, Choices(), None, g, world)
            asked = g  # "the other one" asked about alone: the last turn may settle it
        except ValueError as first:
            error = first
        for instruction, choices, note in self._with_memory(said, world):
            try:
                with choosing(choices):
                    g = understand(self.model, instruction, world)
            except ValueError:
                continue
            if asked is not None and g.question is not None and len(g.question.options) >= len(asked.question.options):
                continue  # the last turn settles nothing the question asks
            turn = self._done(instruction, choices, None, g, world)
            if turn.kind == "question":  # what memory read, then what is still asked
                return replace(turn, message=f"({note}) {turn.message}")
            return replace(turn, message=note)
        if asked is not None:
            return self._done(text, Choices(), None, asked, world)
        raise error

    def _with_memory(self, said: str, world):
        """The line with "it" / "that one" / "the other one" read as the last turn's objects."""
        if not self.objects:
            return
        lex = _lexicon(self.model)
        last = self.objects[0]
        m = _OTHER.search(said)
        if m:
            kind = world.object(last).type
            if m.group(1) != "one":
                from drake_dcg.inference.manipulation_language import block_words

                kind = lex.type_of_noun(block_words(m.group(1), world)) or kind  # SPEC 9.8: "block" names blocks
            others = [o.name for o in world.objects if o.type == kind and o.name not in self.objects]
            if len(others) == 1:
                phrase = _phrase(world, others[0], lex)
                yield (said[:m.start()] + phrase + said[m.end():], Choices().with_object(phrase, others[0]),
                       f"read '{m.group(0)}' as {others[0]} (the one the last turn did not name)")
            return
        m = _IT.search(said)
        if m:
            phrase = _phrase(world, last, lex)
            yield (_IT.sub(phrase, said, count=1), Choices().with_object(phrase, last),
                   f"read '{m.group(0)}' as {last} (the last turn's)")

    def _done(self, instruction: str, choices: Choices, answer, g: Grounding, world) -> Turn:
        if g.question is not None:
            self.pending = (instruction, choices, g)
            return Turn("question", instruction, g, message=g.question.message(), read_as=instruction)
        self.last = (instruction, choices, answer)
        used = [c.child for c in g.explicit if c.child and c.child != START]
        if used:
            self.objects = tuple(dict.fromkeys(used))
        self.motion_started = tuple(world.start_pose or world.robot_pose)
        return Turn("grounding", instruction, g, read_as=instruction)


def _verb_first(said: str, model) -> bool:
    words = said.split()
    return bool(words) and any(t.startswith("VB") for t in _lexicon(model).tags(words[0]))


def _fits_several(error) -> bool:
    return "fits options" in str(error)


def _lexicon(model):
    from drake_dcg.inference.alternatives import _lexicon_of

    return _lexicon_of(model)


def _phrase(world, name: str, lex) -> str:
    """A noun phrase for an object of the scene ("the cone"), fixed to it by the choices."""
    o = world.object(name)
    entry = lex.types.get(o.type) if hasattr(lex, "types") else None
    words = list(getattr(entry, "words", ()) or ())
    noun = words[0] if words else o.type
    return f"the {o.color} {noun}" if o.color else f"the {noun}"
