"""Alternatives (SPEC 8.3): plan every alternative set, choose the one whose plan is shortest.

"go near the red box or the blue crate" grounds to several whole sets; the
robot executes the alternative whose planned motion takes least time among
those that plan, and says for every one what became of it (planned with its
duration, or the reason it could not be planned). Nothing plans: no plan at
all (exit 3 in `run`), each reason named.

Alternatives are independent problems, so with two or more and idle cores
they are planned in worker processes (fork: the workers inherit the loaded
Drake; `PlanResult` pickles, staged trajectories included). No idle core, one
alternative, or `workers=1`: in this process. The figures are in
`bench planning --schema2` (docs/semantics.md).
"""
from __future__ import annotations

import multiprocessing
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Sequence

from drake_dcg.planning.planner import PlannerOptions, PlanResult, plan
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel


@dataclass
class AlternativeOutcome:
    """What planning one alternative gave (index: its place in the grounding's alternatives)."""

    index: int
    result: PlanResult

    @property
    def planned(self) -> bool:
        return bool(self.result.success)

    def describe(self) -> str:
        if self.planned:
            return f"alternative {self.index + 1}: planned, {self.result.duration_s:.2f} s motion"
        return f"alternative {self.index + 1}: not planned ({self.result.message})"

    def to_json(self) -> dict:
        out = {"index": self.index, "planned": self.planned, "solve_s": round(float(self.result.solve_s), 4)}
        if self.planned:
            out["duration_s"] = round(float(self.result.duration_s), 4)
        else:
            out["message"] = self.result.message
        return out


@dataclass
class AlternativesPlan:
    """Every alternative's outcome and the chosen one (None when none planned)."""

    outcomes: list[AlternativeOutcome]
    chosen: int | None
    wall_s: float = 0.0
    workers: int = 1

    @property
    def success(self) -> bool:
        return self.chosen is not None

    @property
    def result(self) -> PlanResult:
        """The chosen alternative's plan, or a failure naming every alternative's reason."""
        if self.chosen is not None:
            return self.outcomes[self.chosen].result
        reasons = " | ".join(o.describe() for o in self.outcomes)
        first = self.outcomes[0].result
        return PlanResult(False, f"no alternative could be planned: {reasons}", conflicts=[
            c for o in self.outcomes for c in o.result.conflicts], infeasible=[
            n for o in self.outcomes for n in o.result.infeasible], joint_names=first.joint_names,
            solve_s=sum(o.result.solve_s for o in self.outcomes), constraints=first.constraints)

    def to_json(self) -> list[dict]:
        return [o.to_json() for o in self.outcomes]


def _plan_one(args) -> PlanResult:
    world, constraints, options = args
    try:
        return plan(world, constraints, options=options)
    except ValueError as e:  # an alternative naming something the planner cannot read
        return PlanResult(False, str(e), constraints=tuple(constraints))


def default_workers(n: int) -> int:
    """Worker processes worth starting for n alternatives: one per idle core (cores minus the
    load average), none for one alternative. On a busy machine forking costs more than it gives:
    `bench planning --schema2` measured 4 alternatives at 2.6 s in one process against 3.2 s in
    two workers with the 2 cores loaded by other work."""
    if n < 2:
        return 1
    cores = os.cpu_count() or 1
    try:
        idle = cores - os.getloadavg()[0]
    except OSError:  # no load average on this platform
        idle = cores
    return max(1, min(n, int(idle)))


def plan_alternatives(world: WorldModel, alternatives: Sequence[Sequence[Constraint]], *,
                      options: PlannerOptions | None = None, workers: int | None = None) -> AlternativesPlan:
    """Plan each alternative set; choose the shortest planned duration (ties: the more probable,
    i.e. the earlier one). `workers` > 1 plans in that many forked processes."""
    if not alternatives:
        raise ValueError("plan_alternatives: no alternative to plan")
    options = options or PlannerOptions()
    jobs = [(world, list(dict.fromkeys(a)), options) for a in alternatives]
    workers = default_workers(len(jobs)) if workers is None else max(1, int(workers))
    t0 = time.perf_counter()
    if workers > 1 and len(jobs) > 1 and "fork" in multiprocessing.get_all_start_methods():
        with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("fork")) as pool:
            results = list(pool.map(_plan_one, jobs))
    else:
        workers = 1
        results = [_plan_one(j) for j in jobs]
    outcomes = [AlternativeOutcome(i, r) for i, r in enumerate(results)]
    planned = [o for o in outcomes if o.planned]
    chosen = min(planned, key=lambda o: (round(o.result.duration_s, 6), o.index)).index if planned else None
    return AlternativesPlan(outcomes, chosen, time.perf_counter() - t0, workers)
