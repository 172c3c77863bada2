"""Constraint sets to motions (SPEC section 4 relations as Drake constraints).

- `relations`: each relation as Drake constraints on the plant's q, plus SPEC's numeric measures;
- `conflicts`: sets with no admissible state, named, found before solving;
- `prediction`: where moving objects will be;
- `planner`: `plan(world, constraints) -> PlanResult` (IK goal, trajectory optimisation, dense check).
"""
from drake_dcg.planning.conflicts import Conflict, PlanningInputError, find_plan_conflicts
from drake_dcg.planning.planner import PlannerOptions, PlanResult, plan

__all__ = ["Conflict", "PlanningInputError", "find_plan_conflicts", "PlannerOptions", "PlanResult", "plan"]
