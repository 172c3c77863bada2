"""Exact-set accuracy of a grounding model on SPEC section 7 cases (SPEC section 6 eval JSON)."""
from __future__ import annotations

import json
from typing import Any, Iterable

from drake_dcg.symbols import canonical, sets_of
from drake_dcg.world import WorldModel


def _sorted_dicts(constraints) -> list[dict[str, str]]:
    return sorted((c.to_dict() for c in constraints), key=lambda d: tuple(d.values()))


class _Asked(Exception):
    """A case's instruction answered with a question (SPEC 9.7)."""


def question_matches(asked, expected) -> bool:
    """Whether a question's options are the expected sets, as a set of sets (SPEC 9.7)."""
    return {canonical(o) for o in asked} == {canonical(o) for o in expected}


def evaluate(model, cases: Iterable) -> dict[str, Any]:
    """{"accuracy", "n", "correct", "questions", "cases": [{"id", "correct", "predicted", "expected", "error"}]}.

    A case is correct when the grounded set equals its constraints exactly, or, for a case
    with SPEC 8.3's `alternatives`, when the grounded alternatives equal them as a set of
    sets; a grounding (or parse) error counts as wrong, its message in "error". Cases with
    alternatives (expected or predicted) report them under "predicted_alternatives" /
    "expected_alternatives". A case expecting a question (SPEC 9.7) is correct when the question's
    options are exactly its sets; a row holds the question asked ("question": text and options)
    and the options expected ("expected_question"); "questions" counts them.
    """
    from drake_dcg.inference.front_end import understand  # SPEC 9.4-9.6 front end around ground_instruction
    from drake_dcg.inference.places import relabel_expected

    out_cases = []
    correct = 0
    for case in cases:
        world = WorldModel.from_scene(case.scene)
        predicted, error, sets, speed, asked, record = None, None, None, 1.0, (), None
        try:
            g = understand(model, case.instruction, world)
            if g.question is not None:  # SPEC 9.7: the readings are asked (exit 2 with the question)
                asked = tuple(o.constraints for o in g.question.options)
                record = {"text": g.question.text,
                          "options": [{"answer": o.answer, "constraints": _sorted_dicts(o.constraints)}
                                      for o in g.question.options]}
                raise _Asked(g.question.message())
            predicted = canonical(g.constraint_set)
            sets = frozenset(g.alternative_sets)
            speed = float((g.extra or {}).get("speed", 1.0))
        except _Asked as e:
            error = f"question: {e}"
        except ValueError as e:  # typed input errors: parse errors, grounding errors
            error = f"{type(e).__name__}: {e}"
        expected_sets = sets_of(case.constraints, getattr(case, "alternatives", ()))
        question = getattr(case, "question", ())
        refusal = getattr(case, "refusal", None)
        if not question and refusal is None:  # SPEC 9.1: expected half-planes (a generated corpus) read as sides
            relabelled, question = relabel_expected(expected_sets, world, case.instruction)
            expected_sets = relabelled if relabelled is not None else expected_sets
        if refusal is not None:  # SPEC 9.7: exit 2, the message naming `mentions`
            ok = error is not None and str(refusal.get("mentions") or "").lower() in error.lower()
        elif question:  # SPEC 9.7: right when the question offers exactly these
            ok = sets is None and bool(asked) and question_matches(asked, question)
        else:
            ok = sets is not None and sets == expected_sets and speed == getattr(case, "speed", 1.0)
        correct += ok
        row = {"id": case.id, "correct": bool(ok),
               "predicted": None if predicted is None else _sorted_dicts(predicted),
               "expected": _sorted_dicts(case.constraints), "error": error}
        if record is not None:  # SPEC 9.7: what was asked, and what a question case expects
            row["question"] = record
        if question:
            row["expected_question"] = [_sorted_dicts(o) for o in question]
        if len(expected_sets) > 1 or (sets is not None and len(sets) > 1):
            row["predicted_alternatives"] = None if sets is None else sorted((_sorted_dicts(s) for s in sets), key=json.dumps)
            row["expected_alternatives"] = sorted((_sorted_dicts(s) for s in expected_sets), key=json.dumps)
        out_cases.append(row)
    n = len(out_cases)
    expected_q = [r for r in out_cases if "expected_question" in r]
    return {"accuracy": (correct / n) if n else 0.0, "n": n, "correct": correct,
            "questions": {"expected": len(expected_q), "asked_right": sum(r["correct"] for r in expected_q),
                          "asked": sum("question" in r for r in out_cases)},
            "cases": out_cases}
