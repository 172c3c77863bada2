"""Constraint sets with no admissible state, found before any solve (SPEC section 5).

Three kinds, each reported with the constraints it involves:
- logic: the same variable active and inverted, touching what must never be
  touched (`symbols.find_conflicts`);
- a path constraint already broken at the start ("while staying away from X"
  with the robot within 2 m of X);
- geometry: no base pose in the workspace satisfies the terminal (and path)
  base relations together, e.g. near an object outside the workspace, or near
  two objects 3 m apart. Checked on a grid of base positions with thresholds
  relaxed by the grid spacing, so only sets that surely fail are reported.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Iterable, Sequence

import numpy as np

from drake_dcg import geometry, spatial, symbols
from drake_dcg.relations.registry import RegisteredNames, get as registered_relation
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

GRID_STEP_M = 0.05
# Every base footprint contains the 0.25 m disc (SPEC section 2): the base
# origin can never be closer than this to an object it must not touch.
BASE_INSCRIBED_RADIUS_M = 0.25
_BASE_RELATIONS = ("proximity", "half_plane_x", "half_plane_y", "orientation", "side", "between")
_BASE_RELATIONS = RegisteredNames(_BASE_RELATIONS, "base_position")  # and drake_dcg.relations' base ones


class PlanningInputError(ValueError):
    """A constraint set the planner cannot read (e.g. it names an object not in the scene)."""


@dataclass(frozen=True)
class Conflict:
    """Constraints that cannot hold together, and why (`stage`: the stage of a staged set, SPEC 8.2)."""

    constraints: tuple[Constraint, ...]
    reason: str
    stage: int | None = None

    def names(self) -> list[str]:
        return [c.describe() for c in self.constraints]

    def to_dict(self) -> dict:
        out = {"constraints": [c.to_dict() for c in self.constraints], "reason": self.reason}
        if self.stage is not None:
            out["stage"] = self.stage
        return out

    def __str__(self) -> str:
        where = f"stage {self.stage}: " if self.stage is not None else ""
        return f"{where}{self.reason}: " + "; ".join(self.names())


def check_children(world: WorldModel, constraints: Iterable[Constraint]) -> None:
    names = set(world.names) | {symbols.START}  # SPEC 9.2: where the robot started is a landmark
    for c in constraints:
        for child in (c.child, c.child2):
            if child is not None and child not in names:
                raise PlanningInputError(f"constraint {c.to_dict()} names '{child}', which is not in the scene "
                                         f"(objects: {', '.join(world.names)})")


def find_plan_conflicts(world: WorldModel, constraints: Sequence[Constraint], *,
                        terminal_world: WorldModel | None = None, check_start: bool = True,
                        stage: int | None = None) -> list[Conflict]:
    """All conflicts of the set in this world; empty when planning may proceed.

    `terminal_world` holds the objects where they will be at the end (moving
    targets); the start-of-path checks use `world` (skipped when `check_start`
    is False: a later stage, whose start is not known yet). `stage` names the
    stage of a staged set the constraints are (SPEC 8.2).
    """
    cs = list(dict.fromkeys(constraints))
    check_children(world, cs)
    out = [Conflict(tuple(g), "these constraints contradict each other", stage) for g in symbols.find_conflicts(cs)]
    for c in cs:
        if c.window == "path" and check_start:
            broken = _broken_at_start(world, c)
            if broken is not None:
                where = "at the start" if stage in (None, 1) else f"where stage {stage} begins"
                out.append(Conflict((c,), f"the path constraint is already broken {where} ({broken})", stage))
    out += gap_conflicts(world, cs, stage)
    for c in cs:  # drake_dcg.relations: a registered relation's own conflicts check
        spec = registered_relation(c.relation)
        reason = spec.conflicts(terminal_world or world, c) if spec is not None and spec.conflicts else None
        if reason:
            out.append(Conflict((c,), reason, stage))
    if out:
        return out
    tw = terminal_world or world
    out += once_conflicts(tw, cs, stage)
    if out:
        return out
    base_cs = [c for c in cs if c.parent == "base" and c.relation in _BASE_RELATIONS and c.window != "once"]
    if base_cs:
        ok, xs, ys = _grid_feasible(tw, base_cs, cs)
        if not ok.any():
            core = _minimal_core(tw, base_cs, cs)
            reason = "no base position in the workspace satisfies these together"
            if len(core) == 1 and core[0].relation == "proximity" and core[0].expression == "active":
                o = tw.object(core[0].child)
                wx0, wx1, wy0, wy1 = tw.workspace
                ws_pose = ((wx0 + wx1) / 2, (wy0 + wy1) / 2, 0.0)
                if not geometry.rects_overlap(ws_pose, (wx1 - wx0, wy1 - wy0), o.pose, o.size[:2],
                                              margin=core[0].bound / 2):
                    reason = f"{o.name} is out of the workspace's reach"
            out.append(Conflict(tuple(core), reason, stage))
    return out


def find_staged_conflicts(world: WorldModel, constraints: Sequence[Constraint], *,
                          terminal_worlds: Sequence[WorldModel] | None = None) -> list[Conflict]:
    """Conflicts of a staged set (SPEC 8.2), stage by stage, before anything is solved.

    Stage k is checked with its own constraints and the stage-less ones (its
    terminal relations against `terminal_worlds[k-1]`, the objects where they
    are predicted at t_k); the start-of-path check runs for stage 1 from the
    start state, and for stage k >= 2 on the grid: when no base position that
    ends stage k-1 (its terminal and path base relations) satisfies stage k's
    path base relations, stage k's path constraint is broken wherever it begins.
    """
    cs = list(dict.fromkeys(constraints))
    check_children(world, cs)
    K = symbols.stages_of(cs)
    out: list[Conflict] = []
    for k in range(1, K + 1):
        here = symbols.stage_constraints(cs, k)
        tw = terminal_worlds[k - 1] if terminal_worlds else world
        out += find_plan_conflicts(world, here, terminal_world=tw, check_start=k == 1, stage=k)
        if k == 1 or out:
            continue
        prev_world = terminal_worlds[k - 2] if terminal_worlds else world
        before = [c for c in symbols.stage_constraints(cs, k - 1) if c.stage == k - 1 and c.parent == "base"
                  and c.window != "once"
                  and c.relation in _BASE_RELATIONS and c.relation != "orientation"]
        path_k = [c for c in here if c.stage == k and c.window == "path" and c.parent == "base"
                  and c.relation in _BASE_RELATIONS and c.relation != "orientation"]
        if not before or not path_k:
            continue
        as_end = [replace(c, window="terminal") for c in before + path_k]
        if not _grid_feasible(prev_world, as_end, cs)[0].any():
            core = [c for c in path_k if not _grid_feasible(prev_world, [replace(x, window="terminal")
                                                                        for x in before + [c]], cs)[0].any()]
            out.append(Conflict(tuple(core or path_k) + tuple(before),
                                f"the path constraint is already broken where stage {k} begins "
                                f"(wherever stage {k - 1} ends)", k))
    return out


def gap_conflicts(world: WorldModel, cs: Sequence[Constraint], stage: int | None = None) -> list[Conflict]:
    """SPEC 9.3: the base between X and Y where the gap between their footprints is narrower than
    the robot's footprint (its smaller side) cannot be."""
    from drake_dcg.place_regions import footprint_gap
    from drake_dcg.scene.schema import ROBOT_FOOTPRINTS

    width = min(ROBOT_FOOTPRINTS.get(world.robot, (0.62, 0.62)))
    out = []
    for c in cs:
        if c.relation == "between" and c.expression == "active":
            gap = footprint_gap(world.object(c.child), world.object(c.child2))
            if gap < width:
                out.append(Conflict((c,), f"the gap between {c.child} and {c.child2} is {gap:.2f} m wide, "
                                          f"narrower than the robot ({width:.2f} m)", stage))
    return out


def once_conflicts(world: WorldModel, cs: Sequence[Constraint], stage: int | None = None) -> list[Conflict]:
    """SPEC 9.3: the once relations of a stage need a base position (with the stage's path base
    relations) where they hold together, on the grid; none is a conflict."""
    once = [c for c in cs if c.window == "once" and c.parent == "base" and c.relation in _BASE_RELATIONS
            and c.relation != "orientation"]
    if not once:
        return []
    path = [replace(c, window="terminal") for c in cs if c.window == "path" and c.parent == "base"
            and c.relation in _BASE_RELATIONS and c.relation != "orientation"]
    as_end = [replace(c, window="terminal") for c in once]
    if _grid_feasible(world, as_end + path, cs)[0].any():
        return []
    return [Conflict(tuple(once) + tuple(c for c in cs if c.window == "path" and c.parent == "base"
                                          and c.relation in _BASE_RELATIONS and c.relation != "orientation"),
                     "no base position on the way satisfies these together", stage)]


def _broken_at_start(world: WorldModel, c: Constraint) -> str | None:
    """A message when path constraint `c` does not hold in the start state, else None."""
    o = world.object(c.child)
    pose = world.robot_pose
    a = c.expression == "active"
    if c.parent == "base" and c.relation == "proximity":
        d = o.footprint_distance(pose[:2])
        if a and d > c.bound:
            return f"the base starts {d:.2f} m from {o.name}, farther than {symbols.metres(c.bound)} m"
        if not a and d < c.bound:
            return f"the base starts {d:.2f} m from {o.name}, within {symbols.metres(c.bound)} m"
    elif c.relation in ("half_plane_x", "half_plane_y"):
        x, y = o.in_frame(pose[:2])
        v = x if c.relation == "half_plane_x" else y
        if (a and v <= 0) or (not a and v >= 0):
            return f"the base starts on the other side of {o.name}"
    elif c.relation in ("side", "between"):
        from drake_dcg.place_regions import point_margins

        if float(point_margins(world, c, np.array([pose[:2]]))[0]) <= 0:
            return f"the base starts outside: {c.describe()}"
    elif c.relation == "orientation":
        ang = math.degrees(geometry.angle_to(pose, o.center))
        if (a and ang > symbols.ORIENTATION_ACTIVE_DEG) or (not a and ang < symbols.ORIENTATION_INVERTED_DEG):
            return f"the base starts at {ang:.0f} deg from {o.name}"
    elif c.parent == "gripper" and c.relation == "proximity" and world.gripper_position is not None:
        d = float(geometry.box_distance_3d(world.gripper_position, o.pose, o.size))
        if a and d > c.bound:
            return f"the gripper starts {d:.2f} m from {o.name}"
        if not a and d < c.bound:
            return f"the gripper starts {d:.2f} m from {o.name}"
    elif c.relation == "contact" and c.expression == "active":
        return f"the {c.parent} does not touch {o.name} at the start"
    elif registered_relation(c.relation) is not None:  # drake_dcg.relations
        m, spec = _registered_margins(world, c, np.array([pose[:2]], float))[0], registered_relation(c.relation)
        if not (m > 0 if spec.strict else m >= -1e-9):
            return f"the base starts outside: {c.describe()}"
    return None


def _registered_margins(world: WorldModel, c: Constraint, P) -> np.ndarray:
    """A registered relation's SPEC margin at base points P (its objects as in `world`)."""
    return registered_relation(c.relation).margins_at(c, P, world.object(c.child),
                                                     world.object(c.child2) if c.child2 else None, world.start_xy)


def _grid(world: WorldModel):
    x0, x1, y0, y1 = world.workspace
    xs = np.arange(x0, x1 + 1e-9, GRID_STEP_M)
    ys = np.arange(y0, y1 + 1e-9, GRID_STEP_M)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    return np.stack([X.ravel(), Y.ravel()], axis=-1)


def _grid_feasible(world: WorldModel, base_cs, all_cs):
    P = _grid(world)
    slack = GRID_STEP_M  # > half the grid diagonal
    ok = np.ones(len(P), dtype=bool)
    arcs = []  # (centre angle array, ) for orientation constraints
    for c in base_cs:
        o = world.object(c.child)
        a = c.expression == "active"
        if c.relation == "proximity":
            d = geometry.rect_distance(P, o.pose, o.size)
            ok &= (d <= c.bound + slack) if a else (d >= c.bound - slack)
        elif c.relation in ("half_plane_x", "half_plane_y"):
            loc = geometry.to_local(P, o.pose)
            v = loc[:, 0] if c.relation == "half_plane_x" else loc[:, 1]
            ok &= (v > -slack) if a else (v < slack)
        elif c.relation in ("side", "between"):
            from drake_dcg.place_regions import point_margins

            ok &= point_margins(world, c, P) > -slack
        elif registered_relation(c.relation) is not None:  # drake_dcg.relations
            ok &= _registered_margins(world, c, P) > -slack
        elif c.relation == "orientation":
            bearing = np.arctan2(o.pose[1] - P[:, 1], o.pose[0] - P[:, 0])
            arcs.append(bearing if a else bearing + math.pi)
    # Arcs of half-width 15 deg intersect iff every pair of centres is within 30 deg.
    width = math.radians(2 * symbols.ORIENTATION_ACTIVE_DEG) + math.radians(2.0)
    for i in range(len(arcs)):
        for j in range(i + 1, len(arcs)):
            diff = np.abs(np.arctan2(np.sin(arcs[i] - arcs[j]), np.cos(arcs[i] - arcs[j])))
            ok &= diff <= width
    # The base cannot stand inside an object it must not touch.
    untouchable = {c.child for c in all_cs if c.relation == "contact" and c.parent == "robot"
                   and c.expression == "inverted"}
    ok &= ~spatial.points_near_footprints(P, [world.object(n) for n in untouchable],
                                          BASE_INSCRIBED_RADIUS_M - slack, inclusive=False)
    return ok, P[:, 0], P[:, 1]


def _minimal_core(world: WorldModel, base_cs, all_cs) -> list[Constraint]:
    """A minimal subset of base_cs that is still infeasible (deletion filter)."""
    core = list(base_cs)
    for c in list(core):
        trial = [x for x in core if x != c]
        if trial and not _grid_feasible(world, trial, all_cs)[0].any():
            core = trial
    return core
