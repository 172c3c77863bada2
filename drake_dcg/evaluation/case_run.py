"""One case's whole pipeline as a worker runs it: ground, plan, simulate, judge.

A worker gets the model as bytes (`ModelSpec`), not as a path, so a Ray node
needs nothing but the installed package: the model folder of the machine
that started the run need not exist there. `worker_setup` loads it once per
worker; `run_case` then takes one `CaseTask` (scene inline, expected sets
parsed) and returns one JSON-ready record. Everything that decides the
verdict is deterministic; only the time figures depend on the machine.
"""
from __future__ import annotations

import hashlib
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drake_dcg.evaluation.judge import grounded_sets, grounding_correct, judge_motion, set_to_json
from drake_dcg.scene.schema import Scene
from drake_dcg.symbols import Constraint

EXIT_BAD_INPUT = 2


@dataclass(frozen=True)
class ModelSpec:
    """A model folder's files as bytes, with a digest that names the model in logs."""

    name: str
    files: tuple[tuple[str, bytes], ...]

    @classmethod
    def from_folder(cls, folder: str | Path) -> "ModelSpec":
        folder = Path(folder)
        files = tuple((str(p.relative_to(folder)), p.read_bytes())
                      for p in sorted(folder.rglob("*")) if p.is_file() and not _derived(p.relative_to(folder)))
        return cls(str(folder), files)

    @property
    def digest(self) -> str:
        h = hashlib.sha256()
        for name, data in self.files:
            h.update(name.encode())
            h.update(hashlib.sha256(data).digest())
        return h.hexdigest()[:16]


def _derived(relative: Path) -> bool:
    """Files a command writes beside a model (`.cache/`, `__pycache__`) are not the model:
    the first command on a fresh checkout creates them, and a log must resume after it."""
    return any(part.startswith(".") or part == "__pycache__" for part in relative.parts)


@dataclass(frozen=True)
class CaseTask:
    index: int
    id: str
    instruction: str
    scene: Scene
    expected: tuple[tuple[Constraint, ...], ...]
    # SPEC 9.7: the options a case expects the product to ask about (then nothing is run), or
    # the refusal it expects ({"exit": 2, "refuse": KIND, "mentions": WORD})
    question: tuple[tuple[Constraint, ...], ...] = ()
    refusal: dict[str, Any] | None = None


class WorkerState:
    """What a worker keeps between cases: the loaded model (and the folder it was written to)."""

    def __init__(self, spec: ModelSpec):
        from drake_dcg.inference import load_model

        self._dir = tempfile.TemporaryDirectory(prefix="drake_dcg_model_")
        root = Path(self._dir.name)
        for name, data in spec.files:
            (root / name).parent.mkdir(parents=True, exist_ok=True)
            (root / name).write_bytes(data)
        self.model = load_model(root)


def worker_setup(spec: ModelSpec) -> WorkerState:
    return WorkerState(spec)


def run_case(state: WorkerState, task: CaseTask) -> dict[str, Any]:
    """The case's record: exit code (as `run` would give), grounding correctness, success, times."""
    from drake_dcg.execution import EXIT_NO_PLAN
    from drake_dcg.inference.front_end import understand as ground_instruction  # SPEC 8.2-8.3, 9.4-9.6
    from drake_dcg.world import WorldModel

    from drake_dcg.inference.evaluate import question_matches
    from drake_dcg.inference.places import relabel_expected

    t0 = time.perf_counter()
    rec: dict[str, Any] = {"index": task.index, "id": task.id}
    world = WorldModel.from_scene(task.scene)
    expected, question = task.expected, task.question
    if not question and task.refusal is None and any(c.relation in ("half_plane_x", "half_plane_y")
                                                     for s in expected for c in s):
        # SPEC 9.1: expected half-planes (a generated corpus) read as sides, as eval without --run does
        relabelled, question = relabel_expected(frozenset(frozenset(s) for s in expected), world, task.instruction)
        expected = tuple(tuple(s) for s in relabelled) if relabelled is not None else expected
    if question:
        rec["expected_question"] = [set_to_json(o) for o in question]

    def times() -> dict[str, float]:
        return {"ground_s": _r(time.perf_counter() - t0), "total_s": _r(time.perf_counter() - t0)}

    try:
        grounding = ground_instruction(state.model, task.instruction, world)
    except ValueError as e:  # the typed input errors of parsing and grounding: `run` exits 2
        refused = _refusal_expected(task.refusal, e)  # SPEC 9.7: a refusal case is right when it is refused so
        return dict(rec, exit_code=EXIT_BAD_INPUT, correct=refused, satisfied=refused, alternative=None,
                    failure=None if refused else f"grounding: {type(e).__name__}: {e}", predicted=None,
                    times=times(), stages=[])
    if grounding.question is not None:  # SPEC 9.7: `run` exits 2 asking; right when it asks exactly these
        asked = [o.constraints for o in grounding.question.options]
        right = (bool(question) and question_matches(asked, question)) or \
            _refusal_expected(task.refusal, grounding.question.message())  # exit 2 naming the word
        return dict(rec, exit_code=EXIT_BAD_INPUT, correct=right, satisfied=right, alternative=None,
                    failure=None if right else f"question: {grounding.question.message()}",
                    question={"text": grounding.question.text,
                              "options": [{"answer": o.answer, "constraints": set_to_json(o.constraints)}
                                          for o in grounding.question.options]},
                    predicted=None, times=times(), stages=[])
    t_ground = time.perf_counter() - t0
    sets = grounded_sets(grounding)
    rec["correct"] = not question and task.refusal is None and grounding_correct(sets, expected)
    rec["predicted"] = None if rec["correct"] else [set_to_json(s) for s in sets]
    outcome, chosen = _execute(task.scene, sets, float((grounding.extra or {}).get("speed", 1.0)))
    t_judge = time.perf_counter()
    if outcome.exit_code == EXIT_NO_PLAN or outcome.recording is None:
        rec.update(exit_code=outcome.exit_code, satisfied=False, alternative=None,
                   failure=f"no plan: {outcome.plan.message}")
    elif question or task.refusal is not None:  # asked or refused by the case: no motion satisfies it
        rec.update(exit_code=outcome.exit_code, satisfied=False, alternative=None,
                   failure="expected a question (SPEC 9.7), the instruction grounded to a set" if question else
                   f"expected a refusal ({task.refusal.get('refuse')}), the instruction grounded to a set")
    else:
        verdict = judge_motion(outcome.recording, expected, task.scene)
        rec.update(exit_code=outcome.exit_code, satisfied=verdict.satisfied, alternative=verdict.alternative,
                   failure=None if verdict.satisfied else "motion broke: " + "; ".join(verdict.violations))
    if len(sets) > 1:
        rec["chosen"] = chosen
    t_end = time.perf_counter()
    sim_s = outcome.recording.real_time_s if outcome.recording is not None else 0.0
    rec["times"] = {"ground_s": _r(t_ground), "solve_s": _r(outcome.plan.solve_s), "sim_s": _r(sim_s),
                    "judge_s": _r(t_end - t_judge), "total_s": _r(t_end - t0)}
    rec["stages"] = _stage_times(outcome)
    return rec


def _refusal_expected(refusal: dict[str, Any] | None, error) -> bool:
    """SPEC 9.7: a case holding "exit": 2 is right when refused with a message naming `mentions`."""
    if refusal is None:
        return False
    return str(refusal.get("mentions") or "").lower() in str(error).lower()


def _execute(scene: Scene, sets: list[tuple[Constraint, ...]], speed: float = 1.0):
    """`run`'s execution (SPEC 8.3): one set is run; of several, the one whose plan is shortest
    among those that plan. Returns (RunOutcome, index of the executed set)."""
    from drake_dcg.execution import run_constraints

    if len(sets) == 1:
        return run_constraints(scene, sets[0], speed=speed), 0
    from drake_dcg.planning.planner import plan
    from drake_dcg.world import WorldModel

    world = WorldModel.from_scene(scene)
    best, best_duration = 0, None
    for k, s in enumerate(sets):
        result = plan(world, list(dict.fromkeys(s)))
        if result.success and (best_duration is None or result.duration_s < best_duration):
            best, best_duration = k, result.duration_s
    return run_constraints(scene, sets[best], speed=speed), best


def _stage_times(outcome) -> list[dict[str, Any]]:
    """Per stage: solve time and simulated motion time (SPEC 8.2). The planner's per-stage
    solve times are used where it gives them (`plan.stages`, items with `solve_s`), the stage
    ends where the recording has them (`recording.stage_ends`); otherwise one row, the whole motion."""
    plan, recording = outcome.plan, outcome.recording
    ends = list(getattr(recording, "stage_ends", None) or []) if recording is not None else []
    if recording is not None and not ends and len(recording):
        ends = [float(recording.t[-1])]
    solves = [getattr(s, "solve_s", None) for s in (getattr(plan, "stages", None) or [])]
    if len(solves) != max(len(ends), 1):
        solves = [plan.solve_s] + [None] * (max(len(ends), 1) - 1)
    rows, start = [], 0.0
    for k, solve in enumerate(solves):
        row: dict[str, Any] = {"stage": k + 1, "solve_s": None if solve is None else _r(solve)}
        if k < len(ends):
            row["motion_s"] = _r(ends[k] - start)
            start = ends[k]
        rows.append(row)
    return rows


def _r(x: float) -> float:
    return round(float(x), 4)
