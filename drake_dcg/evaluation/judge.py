"""Judging one end-to-end case: was the grounding right, and did the motion do what the case asks.

A case expects one set or, by SPEC section 8.3, several alternative sets; the
grounding is right when its sets equal the expected ones as a set of sets,
and the motion succeeds when it satisfies any expected alternative (SPEC
section 4, applied by `execution.judge`).

EXTENSION POINT (SPEC 8.2 stages, 8.3 alternatives, 8.1 distances). Everything
that depends on what the grounding library exposes is in the two functions
marked below, so that new fields need a change here and nowhere else:
- `grounded_sets` reads `Grounding.alternatives` when the grounding has it
  (a list of sets, each of Constraints or (Constraint, probability) pairs),
  else the single set `Grounding.constraints`.
- `judge_motion` hands each expected set to `execution.judge` unchanged, so
  a `Constraint` that carries `stage` or `distance` is judged however
  `execution.judge` judges it (stage ends from the recording); nothing here
  looks inside a constraint.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Sequence

from drake_dcg.symbols import Constraint, canonical


@dataclass(frozen=True)
class MotionVerdict:
    satisfied: bool
    alternative: int | None        # index of the first expected set the motion satisfies
    violations: tuple[str, ...]    # of the first expected set, when none is satisfied


def _as_constraints(items: Iterable[Any]) -> tuple[Constraint, ...]:
    return tuple(x[0] if isinstance(x, tuple) else x for x in items)


# -- EXTENSION POINT: what a grounding offers ------------------------------------------------
def grounded_sets(grounding) -> list[tuple[Constraint, ...]]:
    """The grounding's alternative sets, most probable first (one set for a plain grounding)."""
    alternatives = getattr(grounding, "alternatives", None)
    if alternatives:
        return [_as_constraints(a) for a in alternatives]
    return [_as_constraints(grounding.constraints)]


def judge_motion(recording, expected: Sequence[Sequence[Constraint]], scene) -> MotionVerdict:
    """Whether the recorded motion satisfies any expected set (SPEC 4 via execution.judge)."""
    from drake_dcg.execution import judge

    first_violations: tuple[str, ...] = ()
    for k, constraints in enumerate(expected):
        try:
            j = judge(recording, list(constraints), scene)
        except ValueError as e:  # e.g. a staged expected set, a motion executed without those stages
            if k == 0:
                first_violations = (str(e),)
            continue
        if j.satisfied:
            return MotionVerdict(True, k, ())
        if k == 0:
            first_violations = tuple(j.violations)
    return MotionVerdict(False, None, first_violations)
# -- end of the extension point --------------------------------------------------------------


def grounding_correct(grounded: Sequence[Sequence[Constraint]], expected: Sequence[Sequence[Constraint]]) -> bool:
    """Exact-set accuracy (SPEC 7), alternatives compared as a set of sets (SPEC 8.3)."""
    return {canonical(s) for s in grounded} == {canonical(s) for s in expected}


def set_to_json(constraints: Iterable[Constraint]) -> list[dict]:
    """A set as sorted constraint objects (sets are unordered; sorting makes logs comparable)."""
    return sorted((c.to_dict() for c in dict.fromkeys(constraints)),
                  key=lambda d: tuple(str(v) for v in d.values()))
