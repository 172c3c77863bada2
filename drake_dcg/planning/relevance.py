"""Which objects can matter to a motion, and distance queries that cost what those objects cost.

A large scene has hundreds of objects and a motion passes a handful. The
planning plant holds only the objects that can matter (`planning_objects`:
SceneGraph's bookkeeping is quadratic in its geometries), the ones left out
are proven clear by a lower bound of their distance (`OutsidePlant`), and
the planner's optimiser gets collision constraints only for the RELEVANT objects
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
ROBOT_REACH_M = 1.5      # no robot geometry reaches farther from the base origin (tests/test_scale.py)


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
    named = list(dict.fromkeys(n for c in constraints if not c.is_implicit_collision
                               for n in (c.child, c.child2) if n))  # SPEC 9.3: between names two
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
    named = {n for c in constraints if not c.is_implicit_collision for n in (c.child, c.child2) if n}
    away = max([float(c.bound or 0.0) for c in constraints
                if c.relation == "proximity" and c.expression == "inverted" and not c.is_implicit_collision],
               default=0.0)
    # The goal region reaches a relation's bound beyond a named object's footprint.
    goal = max([float(c.bound or 0.0) + spatial.half_diagonal(world.object(c.child).size)
                for c in constraints if not c.is_implicit_collision and c.relation == "proximity"], default=0.0)
    width = robot_radius + clearance + CORRIDOR_SLACK_M + max(away, goal)
    C = np.array([o.pose[:2] for o in objects], float)
    R = np.array([spatial.half_diagonal(o.size) for o in objects], float)
    gap = np.full(len(objects), np.inf)
    for a, b in corridor(world, constraints):
        gap = np.minimum(gap, _segment_distance(C, a, b) - R)
    start = np.array(world.robot_pose[:2], float)
    near_start = np.linalg.norm(C - start, axis=1) - R <= START_RADIUS_M + robot_radius
    keep = {o.name for o, g, s in zip(objects, gap, near_start) if g <= width or s}
    keep |= _near_registered_regions(world, constraints, C, R + width)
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


def _near_registered_regions(world: WorldModel, constraints: Sequence[Constraint], centres, reach) -> set[str]:
    """drake_dcg.relations: a registered relation's region need not lie around its object (a line
    along it), so the objects whose centre is within `reach` of the region are kept too."""
    from drake_dcg.relations.registry import get as registered_relation

    out: set[str] = set()
    for c in constraints:
        spec = registered_relation(c.relation)
        if spec is None or not spec.draws_base_region:
            continue
        m = spec.margins_at(c, centres, world.object(c.child), world.object(c.child2) if c.child2 else None,
                            world.start_xy)
        out |= {o.name for o, mi, r in zip(world.objects, m, reach) if mi >= -r}
    return out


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


def _bounding_radius(shape) -> float:
    """Radius of a sphere around the geometry's origin that holds the shape (inf when unknown)."""
    from pydrake.geometry import Box, Capsule, Cylinder, Ellipsoid, Sphere

    if isinstance(shape, Sphere):
        return shape.radius()
    if isinstance(shape, Box):
        return 0.5 * float(np.linalg.norm([shape.width(), shape.depth(), shape.height()]))
    if isinstance(shape, Cylinder):
        return math.hypot(shape.radius(), 0.5 * shape.length())
    if isinstance(shape, Capsule):
        return shape.radius() + 0.5 * shape.length()
    if isinstance(shape, Ellipsoid):
        return max(shape.a(), shape.b(), shape.c())
    return math.inf


class CandidateDistances:
    """(robot, gripper) signed distances to the objects that can be within `cap`, pair by pair.

    For a plant whose context cannot take extra collision filters (the
    simulation: filters would change its contacts) and whose ground (a
    HalfSpace) has no signed distance to boxes, a broadphase query is not an
    option. A coarse check stands in: each robot frame is bounded by a sphere
    (its collision geometries' offsets plus bounding radii), each object by a
    sphere around its body origin, and only the objects whose sphere comes
    within `cap` of some robot sphere (horizontal centre distance, so a lower
    bound of the true distance) are measured exactly; the rest are farther.
    """

    def __init__(self, gi, *, cap: float = DISTANCE_CAP_M, fixed_xy: dict | None = None):
        self.gi, self.cap = gi, float(cap)
        self.names = list(gi.objects)
        self.gripper = set(gi.gripper)
        self._frames = None
        fixed_xy = fixed_xy or {}
        # Objects that never move here keep their row; the others are read at every sample.
        self._C = np.array([fixed_xy[n][:2] if n in fixed_xy else (0.0, 0.0) for n in self.names], float)
        self._live = [(k, n) for k, n in enumerate(self.names) if n not in fixed_xy]

    def _setup(self, inspector) -> None:
        def reach(g) -> float:
            return float(np.linalg.norm(inspector.GetPoseInFrame(g).translation())
                         + _bounding_radius(inspector.GetShape(g)))

        frames: dict = {}
        members: dict = {}
        for g in self.gi.robot:
            f = inspector.GetFrameId(g)
            frames[f] = max(frames.get(f, 0.0), reach(g))
            members.setdefault(f, []).append(g)
        self._frames = list(frames)
        self._R = np.array([frames[f] for f in self._frames])
        self._members = [members[f] for f in self._frames]
        self._grips = [any(g in self.gripper for g in members[f]) for f in self._frames]
        self._r = np.array([max([reach(g) for g in self.gi.objects[n]], default=0.0) for n in self.names])

    def measure(self, query_object, object_xy) -> tuple[dict, dict]:
        """object_xy: name -> (x, y, ...) of each object's body origin now (read for the objects not
        fixed at construction); returns (robot, gripper) distance dicts."""
        if self._frames is None:
            self._setup(query_object.inspector())
        cap = self.cap
        rd = {n: cap for n in self.names}
        gd = dict(rd)
        if not self.names:
            return rd, gd
        P = np.array([query_object.GetPoseInWorld(f).translation()[:2] for f in self._frames])
        C = self._C
        for k, n in self._live:
            C[k] = object_xy[n][:2]
        gap = np.sqrt(((C[:, None, :] - P[None, :, :]) ** 2).sum(-1)) - self._R[None, :] - self._r[:, None]
        for k in np.nonzero(gap.min(axis=1) <= cap)[0]:
            n = self.names[int(k)]
            r_min = g_min = cap
            # Nearest frames first; a frame whose lower bound cannot beat what is known is skipped.
            for j in np.argsort(gap[k]):
                bound = gap[k, j]
                grip = self._grips[j]
                if bound >= r_min and not (grip and bound < g_min):
                    continue
                for a in self._members[j]:
                    for h in self.gi.objects[n]:
                        d = query_object.ComputeSignedDistancePairClosestPoints(a, h).distance
                        r_min = min(r_min, d)
                        if a in self.gripper:
                            g_min = min(g_min, d)
            rd[n], gd[n] = r_min, g_min
        return rd, gd


SIM_FREE_MARGIN_M = ROBOT_REACH_M + DISTANCE_CAP_M  # beyond: farther than the cap from any robot geometry
SIM_SWEEP_EXTRA_S = 2.0  # moving objects are followed this long past the motion's end


def anchored_for_simulation(scene, plan_result, *, margin: float = SIM_FREE_MARGIN_M,
                            settle_s: float = 0.5) -> set[str]:
    """Static objects the simulated motion cannot disturb (to weld: scene/build.add_scene_to_builder).

    An object stays free when its footprint comes within `margin` of a base
    position of the plan or of a moving object's straight sweep (until the
    motion ends plus SIM_SWEEP_EXTRA_S); everything else is anchored. A static
    object at rest with friction stays put unless something touches it, so
    anchoring the unreachable ones changes no recorded pose. Nothing is
    anchored without a plan.
    """
    if plan_result is None or getattr(plan_result, "q", None) is None or not scene.objects:
        return set()
    names = list(plan_result.joint_names)
    if "base_x" not in names or "base_y" not in names:
        return set()
    path = np.asarray(plan_result.q, float)[:, [names.index("base_x"), names.index("base_y")]]
    path = path + (np.array(scene.robot_pose[:2], float) - path[0])  # the base joints translate in the world
    world = WorldModel.from_scene(scene)
    moving = set(prediction.moving_names(world))
    horizon = float(plan_result.duration_s) + settle_s + SIM_SWEEP_EXTRA_S
    sweep = [np.array(prediction.predict_pose(world, n, t)[:2]) for n in moving
             for t in np.linspace(0.0, horizon, max(2, int(horizon * 10)))]
    r_moving = max([spatial.half_diagonal(world.object(n).size) for n in moving], default=0.0)
    static = [o for o in world.objects if o.name not in moving]
    if not static:
        return set()
    C = np.array([o.pose[:2] for o in static], float)
    R = np.array([spatial.half_diagonal(o.size) for o in static], float)
    gap = spatial.nearest_distances(path, C) - R  # a scan in small scenes (no scipy.spatial import)
    if sweep:
        gap = np.minimum(gap, spatial.nearest_distances(np.array(sweep), C) - R - r_moving)
    return {o.name for o, g in zip(static, gap) if g > margin}


class CollisionChecks:
    """The dense check's constraints per sample, costing what the objects near the robot cost.

    The implicit collision constraint of a static object (contact(robot, X,
    path, inverted)) is evaluated only at the samples where the broadphase
    (`robot_object_distances`) found X within the cap; at every other sample
    X is farther than the cap, so its margin is at least cap - CONTACT_M,
    which `initial()` records. Every other constraint is evaluated always.
    """

    def __init__(self, constraints: Sequence[Constraint], moving: Iterable[str], cap: float = DISTANCE_CAP_M):
        from drake_dcg.symbols import CONTACT_M

        moving = set(moving)
        self.cap = float(cap)
        self.by_object = {c.child: c for c in constraints if c.is_implicit_collision and c.child not in moving}
        picked = set(self.by_object.values())
        self.always = [c for c in constraints if c not in picked]
        self.far_margin = self.cap - CONTACT_M

    def initial(self) -> dict:
        return {c: self.far_margin for c in self.by_object.values()}

    def at(self, dists: dict) -> list[Constraint]:
        near = [self.by_object[n] for n, (rd, _) in dists.items() if rd < self.cap and n in self.by_object]
        return self.always + near


def worst_collision_margin(recording, c: Constraint) -> tuple[float, float]:
    """(worst SPEC margin, its time) of an implicit collision constraint over a whole recording,
    vectorised: its margin at a sample is the robot distance minus CONTACT_M, so the worst is at the
    closest sample (the first NaN, when a distance is missing, as the per-sample judge has it)."""
    from drake_dcg.symbols import CONTACT_M

    d = recording.robot_distance.get(c.child)
    if d is None:
        return float("nan"), float(recording.t[0])
    d = np.asarray(d, float)
    nan = np.flatnonzero(np.isnan(d))
    k = int(nan[0]) if len(nan) else int(np.argmin(d))
    return float(d[k] - CONTACT_M), float(recording.t[k])


def planning_objects(world: WorldModel, constraints: Sequence[Constraint]) -> tuple:
    """The objects a planning plant holds: the relevant ones for a robot of ROBOT_REACH_M.

    SceneGraph's bookkeeping grows with the square of its geometries
    (registering 2,000 boxes takes 49 s and a context 16 s, 4,000: 280 s and
    3.7 GB), so a large scene's planning plant holds only the objects that
    can matter; `OutsidePlant` proves the motion clear of the rest.
    """
    keep = relevant_objects(world, constraints, robot_radius=ROBOT_REACH_M)
    return tuple(o for o in world.objects if o.name in keep)


class OutsidePlant:
    """Lower bounds of the robot's distance to the static objects a planning plant left out.

    No robot geometry reaches farther than ROBOT_REACH_M from the base origin,
    so an object's footprint distance from the base minus that reach bounds
    its distance to the robot from below. Objects the cKDTree finds within
    cap + reach of the base get that bound (a motion that comes close to one
    fails the dense check: it cannot be measured exactly here, so it is not
    claimed clear); the others are reported at the cap.
    """

    def __init__(self, world: WorldModel, in_plant: Iterable[str], cap: float = DISTANCE_CAP_M):
        moving = set(prediction.moving_names(world))
        inside = set(in_plant)
        self.cap = float(cap)
        self.index = spatial.FootprintIndex([o for o in world.objects if o.name not in inside | moving])

    def distances(self, base_xy) -> dict[str, tuple[float, float]]:
        out = {}
        if not len(self.index):
            return out
        for name in self.index.near_point(base_xy, self.cap + ROBOT_REACH_M):
            o = self.index.objects[self.index.index[name]]
            d = max(o.footprint_distance(base_xy) - ROBOT_REACH_M, -ROBOT_REACH_M)
            out[name] = (d, d)
        return out
