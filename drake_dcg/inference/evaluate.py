"""Exact-set accuracy of a grounding model on SPEC section 7 cases (SPEC section 6 eval JSON)."""
from __future__ import annotations

from typing import Any, Iterable

from drake_dcg.symbols import canonical
from drake_dcg.world import WorldModel


def _sorted_dicts(constraints) -> list[dict[str, str]]:
    return sorted((c.to_dict() for c in constraints), key=lambda d: tuple(d.values()))


def evaluate(model, cases: Iterable) -> dict[str, Any]:
    """{"accuracy", "n", "correct", "cases": [{"id", "correct", "predicted", "expected", "error"}]}.

    A case is correct when the grounded set equals its constraints exactly; a
    grounding (or parse) error counts as wrong, its message in "error".
    """
    out_cases = []
    correct = 0
    for case in cases:
        world = WorldModel.from_scene(case.scene)
        predicted, error = None, None
        try:
            g = model.ground(case.instruction, world)
            predicted = canonical(g.constraint_set)
        except ValueError as e:  # typed input errors: parse errors, grounding errors
            error = f"{type(e).__name__}: {e}"
        ok = predicted is not None and predicted == canonical(case.constraints)
        correct += ok
        out_cases.append({"id": case.id, "correct": bool(ok),
                          "predicted": None if predicted is None else _sorted_dicts(predicted),
                          "expected": _sorted_dicts(case.constraints), "error": error})
    n = len(out_cases)
    return {"accuracy": (correct / n) if n else 0.0, "n": n, "correct": correct, "cases": out_cases}
