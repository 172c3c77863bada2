"""Which objects can matter to a motion, and distance queries that cost what those objects cost.

A large scene has hundreds of objects and a motion passes a handful. The
planner's optimiser gets collision constraints only for the RELEVANT objects
(`relevant_objects`: near the start, the goal region and the corridor between
them, and the moving objects whose predicted sweep crosses that corridor),
through Drake's own collision filters on its contexts (`restrict`); every
other robot-object pair is filtered there. The proof stays complete: the
planner's final dense check measures every object (`robot_object_distances`:
SceneGraph's broadphase `ComputeSignedDistancePairwiseClosestPoints` with a
distance cap on a context that filters nothing between robot and objects), so
an object outside the corridor that the motion would hit is still caught; the
planner then lifts the filter for it (`widen`) and re-solves.

Corridor width: the robot's reach radius plus the clearance margins plus
`CORRIDOR_SLACK_M` for detours. A detour wider than that is still safe (the
dense check), it only costs a re-solve.
"""
from __future__ import annotations

import math
from typing import Iterable, Sequence

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration, GeometrySet

from drake_dcg import spatial
from drake_dcg.planning import prediction
from drake_dcg.planning.relations import filter_robot_pairs
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

CORRIDOR_SLACK_M = 1.5   # room for a detour around an obstacle in the corridor
START_RADIUS_M = 1.0     # objects this close to the start matter (the arm moves at the start)
DISTANCE_CAP_M = 1.0     # dense-check distances beyond this are reported as this (they hold anyway)


def _segment_distance(C: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from points C (N, 2) to segment a-b."""
    ab = b - a
    L2 = float(ab @ ab)
    if L2 < 1e-12:
        return np.linalg.norm(C - a, axis=1)
    t = np.clip((C - a) @ ab / L2, 0.0, 1.0)
    return np.linalg.norm(C - (a + t[:, None] * ab), axis=1)


def corridor(world: WorldModel, constraints: Sequence[Constraint]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Segments from the start to every object the set names (the goal region lies around them),
    and between those objects (a path may visit them in turn); just the start when none is named."""
    start = np.array(world.robot_pose[:2], float)
    named = list(dict.fromkeys(c.child for c in constraints if not c.is_implicit_collision))
    points = [np.array(world.object(n).pose[:2], float) for n in named]
    segs = [(start, p) for p in points]
    segs += [(points[i], points[j]) for i in range(len(points)) for j in range(i + 1, len(points))]
    return segs or [(start, start)]


def relevant_objects(world: WorldModel, constraints: Sequence[Constraint], *, robot_radius: float,
                     clearance: float = 0.0, horizon_s: float = 10.0) -> set[str]:
    """Names of the objects the motion can meet (module docstring), a superset by construction:

    every object the set names; every static object whose footprint comes
    within the corridor's width (robot radius + clearance + slack, more when
    the set keeps the base away from something: its goal region lies farther
    out) of a corridor segment or within START_RADIUS_M + robot radius of the
    start; every moving object whose sweep until it stops (or `horizon_s`)
    comes within that width. Cost: O(objects x segments), numpy.
    """
    objects = world.objects
    if not objects:
        return set()
    named = {c.child for c in constraints if not c.is_implicit_collision}
    away = max([float(c.bound or 0.0) for c in constraints
                if c.relation == "proximity" and c.expression == "inverted" and not c.is_implicit_collision],
               default=0.0)
    width = robot_radius + clearance + CORRIDOR_SLACK_M + away
    C = np.array([o.pose[:2] for o in objects], float)
    R = np.array([spatial.half_diagonal(o.size) for o in objects], float)
    gap = np.full(len(objects), np.inf)
    for a, b in corridor(world, constraints):
        gap = np.minimum(gap, _segment_distance(C, a, b) - R)
    start = np.array(world.robot_pose[:2], float)
    near_start = np.linalg.norm(C - start, axis=1) - R <= START_RADIUS_M + robot_radius
    keep = {o.name for o, g, s in zip(objects, gap, near_start) if g <= width or s}
    segs = corridor(world, constraints)
    for name in prediction.moving_names(world):
        o = world.object(name)
        t_stop = min(prediction.stop_time(world, name), horizon_s)
        p0 = np.array(o.pose[:2], float)
        p1 = np.array(prediction.predict_pose(world, name, t_stop)[:2], float)
        r = spatial.half_diagonal(o.size)
        # Sweep segment against corridor segments: sample the sweep finely enough for the width.
        n = max(2, int(math.ceil(np.linalg.norm(p1 - p0) / max(width, 0.25))) + 1)
        S = np.linspace(p0, p1, n)
        d = min(float(_segment_distance(S, a, b).min()) for a, b in segs)
        if d - r <= width + max(width, 0.25) or np.linalg.norm(S - start, axis=1).min() - r <= width:
            keep.add(name)
    return keep | named


def _robot_set(gi) -> GeometrySet:
    return GeometrySet(list(gi.robot))


def restrict(prob) -> set[str]:
    """Filter, on the planner's optimisation contexts, the robot's pairs with every object that
    cannot matter (relevant_objects); returns the relevant names (kept on `prob.relevant`).

    `prob` is the planner's _Problem: world, constraints, gi (GeometryIndex),
    pp (PlanningPlant), ctx_all / ctx_static, robot_radius, options.margins.
    Also gives `prob` the dense check's context `ctx_check` / `pc_check`, in
    which no robot-object pair is filtered.
    """
    m = prob.options.margins
    keep = relevant_objects(prob.world, prob.constraints, robot_radius=prob.robot_radius,
                            clearance=max(m.collision_m + m.influence_m, m.moving_clearance_m))
    # The dense check's context: every robot-object pair measured (the proof covers every object).
    prob.ctx_check = prob.pp.diagram.CreateDefaultContext()
    filter_robot_pairs(prob.pp.scene_graph, prob.pp.scene_graph.GetMyMutableContextFromRoot(prob.ctx_check),
                       prob.gi, keep_objects=set(prob.gi.objects))
    prob.pc_check = prob.plant.GetMyMutableContextFromRoot(prob.ctx_check)
    far = [g for name, gs in prob.gi.objects.items() if name not in keep for g in gs]
    if far:
        for ctx in (prob.ctx_all, prob.ctx_static):
            sgc = prob.pp.scene_graph.GetMyMutableContextFromRoot(ctx)
            prob.pp.scene_graph.collision_filter_manager(sgc).Apply(
                CollisionFilterDeclaration().ExcludeBetween(_robot_set(prob.gi), GeometrySet(far)))
    prob.relevant = set(keep)
    return prob.relevant


def widen(prob, names: Iterable[str]) -> list[str]:
    """Lift the filter for objects the dense check found the motion too close to (outside the
    relevant set); returns the names newly made relevant. Moving objects stay filtered from the
    static context (their clearance is written in time)."""
    relevant = getattr(prob, "relevant", None)
    if relevant is None:
        return []
    new = [n for n in dict.fromkeys(names) if n in prob.gi.objects and n not in relevant]
    if not new:
        return []
    for ctx, skip in ((prob.ctx_all, set()), (prob.ctx_static, prob.moving)):
        gs = [g for n in new if n not in skip for g in prob.gi.objects[n]]
        if gs:
            sgc = prob.pp.scene_graph.GetMyMutableContextFromRoot(ctx)
            prob.pp.scene_graph.collision_filter_manager(sgc).Apply(
                CollisionFilterDeclaration().AllowBetween(_robot_set(prob.gi), GeometrySet(gs)))
    relevant.update(new)
    return new


def _owner_map(gi) -> dict:
    owner = getattr(gi, "_owner_of", None)
    if owner is None:
        owner = {g: name for name, gs in gi.objects.items() for g in gs}
        gi._owner_of = owner
    return owner


def robot_object_distances(query_object, gi, names: Iterable[str], *,
                           cap: float = DISTANCE_CAP_M) -> dict[str, tuple[float, float]]:
    """(robot, gripper) minimum signed distance to each of `names`, capped at `cap`.

    One broadphase query over every unfiltered pair within `cap` (Drake's
    ComputeSignedDistancePairwiseClosestPoints), so the cost follows the
    objects near the robot; pairs that are not robot-object are ignored. The
    context must leave unfiltered the robot-object pairs to be measured.
    """
    names = list(names)
    out = {n: (cap, cap) for n in names}
    robot = set(gi.robot)
    gripper = set(gi.gripper)
    owner = _owner_map(gi)
    for r in query_object.ComputeSignedDistancePairwiseClosestPoints(cap):
        a, b = r.id_A, r.id_B
        if a in robot and b in owner:
            g, obj = a, owner[b]
        elif b in robot and a in owner:
            g, obj = b, owner[a]
        else:
            continue
        if obj not in out:
            continue
        rd, gd = out[obj]
        d = float(r.distance)
        out[obj] = (min(rd, d), min(gd, d) if g in gripper else gd)
    return out
