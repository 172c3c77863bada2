"""Sets-alone training of manipulation cases (SPEC 9.8, issue 20): what the DCG learns from them.

A pick-and-place instruction ("place the brick behind the yellow table") is not a DCG parse:
`inference.manipulation_language` reads its clauses by rule and asks the DCG only for the object
of each noun phrase, each as "go to NP" (and for its motion clauses, "head to the cup"). So the
DCG's part of a plain manipulation case is those readings. This module finds them from the set
alone: it runs the rule layer with a stand-in for the DCG that answers each "go to ..." it is asked
with one object, searching the objects the set names (depth first, a few noun phrases deep) until
the rule layer's set is the case's set. Each answer is then a plain case of its own ("go to the
brick" = near orange_block), learned by the same E-step as every other case. Nothing else is
guessed: a case no choice of objects explains stays unexplained.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

from drake_dcg.inference.examples import Example
from drake_dcg.inference.result import Grounding
from drake_dcg.symbols import FLOOR, START, Constraint, with_implicit_constraints
from drake_dcg.world import WorldModel

MAX_READINGS = 6  # noun phrases and motion clauses one manipulation case may ask about
MAX_RUNS = 3000  # rule-layer runs the search may take for one case (each is a few regular expressions)


class _Need(Exception):
    """The rule layer asked for a reading beyond the answers chosen so far."""


def _go_to(text: str, obj: str) -> Grounding:
    c = Constraint("proximity", "base", obj, "terminal", "active")
    return Grounding(text, ((c, 1.0),), (), None, 0.0, 0.0)


def _rule_set(instruction: str, world: WorldModel, lexicon, answers: list[str], asked: list[str]):
    """The rule layer's explicit constraints with the i-th reading answered by answers[i]."""
    from drake_dcg.inference.manipulation_language import ground_manipulation

    def stand_in(_model, text: str, _world) -> Grounding:
        i = len(asked)
        if i >= len(answers):
            raise _Need(text)
        asked.append(text)
        return _go_to(text, answers[i])

    g = ground_manipulation(None, instruction, world, stand_in, lexicon)
    return None if g is None else frozenset(c for c, _ in g.constraints if not c.is_implicit_collision)


def manipulation_readings(ex: Example, lexicon, labels: Callable | None = None) -> list[Example] | None:
    """The "go to X" cases the DCG's groundings of `ex` must give, or None (no manipulation
    clause, or no choice of objects makes the rule layer give the case's set).

    `labels` maps a constraint list to the labels the training set uses (SPEC 9.1's sides as the
    DCG's half-planes); the rule layer's set is compared through it."""
    from drake_dcg.language.normalize import read_request

    world = WorldModel.from_scene(ex.scene)
    try:  # SPEC 9.4's courtesy and framing ("can you take this brick") as the front end reads them
        text = " ".join(read_request(ex.instruction, lexicon).tokens)
    except ValueError:
        return None
    want = frozenset(c for c in ex.constraints if not c.is_implicit_collision)
    # the objects the set names first (each noun phrase's likely answer), then the scene's others
    # ("take the glass off the table": the table is in no constraint)
    named = list(dict.fromkeys([o for c in ex.constraints if not c.is_implicit_collision
                                for o in (c.child, c.parent, c.child2) if o in world.names]
                               + [o for o in world.names if o not in (FLOOR, START)]))
    relabel = labels or (lambda cs: cs)
    found: list[tuple[list[str], list[str]]] = []
    runs = [0]

    def search(answers: list[str]) -> bool:
        asked: list[str] = []
        runs[0] += 1
        if runs[0] > MAX_RUNS:
            return False
        try:
            got = _rule_set(text, world, lexicon, answers, asked)
        except _Need:
            if len(answers) >= MAX_READINGS:
                return False
            return any(search(answers + [o]) for o in named)
        except ValueError:  # a refusal of this choice (not graspable, two objects, ...)
            return False
        if got is None:
            return False
        if frozenset(relabel(list(got))) == want:
            found.append((answers, asked))
            return True
        return False

    try:
        if not search([]) or not found:
            return None
    except ValueError:
        return None
    answers, asked = found[0]
    out = []
    for k, (text, obj) in enumerate(zip(asked, answers)):
        cs = with_implicit_constraints([Constraint("proximity", "base", obj, "terminal", "active")], world.names)
        out.append(replace(ex, id=f"{ex.id}#{k + 1}", instruction=text, constraints=tuple(cs), phrases=(), tree=None,
                           alternatives=()))
    return out
