"""Pick-and-place motions (SPEC 9.8): the phases of a pick and of a place, planned in Drake.

A pick is approach (base and arm to the pre-grasp, the arm tucked while the base travels),
pre-grasp (gripper 0.10 m back along the grasp's approach axis, fingers open), straight-line
approach (the gripper slides along its axis to the grasp), close (the fingers squeeze) and
lift (straight up). A place is carry (the object held as part of the robot), pre-place
(0.10 m above the placement), descend, open and retreat (back along the approach axis).

Every configuration is found by `InverseKinematics` on a planning plant (SNOPT, joint limits,
the minimum-distance bound against everything the phase must not touch); base and arm are
solved together for the pre-grasp and the pre-place, the base held for the straight-line
phases. Between configurations the motion is a joint-space line timed by the velocity limits
(zero velocity at each phase boundary, so the base settles before the descent), checked
densely against the plant's signed distances; a base travel the straight line cannot make is
seeded with a detour around the obstacles and smoothed by `KinematicTrajectoryOptimization`
with minimum-distance constraints, as the navigation planner does (planner.py).

While the object is carried, the planning plant welds it to the gripper frame and filters its
collisions with the robot (build.build_planning_plant(attached=...)): the held object is part
of the robot for collision checking and must clear everything but its supports.

The trajectory commands the fingers too (the finger joints are part of q): open while
approaching, 0 (fully closed) while holding, so each finger's PD controller presses with its
effort limit (40 N on the mobile_manipulator, 20 N on the youbot; docs/semantics.md).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration, GeometrySet
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import SnoptSolver, SolverOptions
from pydrake.trajectories import PiecewisePolynomial

from drake_dcg.planning import grasps as gr
from drake_dcg.planning import placements as pl
from drake_dcg.planning.planner import PlanResult
from drake_dcg.planning.reach_map import reach_ahead, reach_score
from drake_dcg.scene.build import build_planning_plant, resting_heights
from drake_dcg.scene.models import nominal_positions, object_mass

FINGERS = ("finger_left_joint", "finger_right_joint")
TRAVEL_CLEARANCE_M = 0.03   # robot and held object keep this from everything while the base travels
ARM_CLEARANCE_M = 0.024     # and this near the object and its surfaces (SPEC 4: robot >= 0.02 m from all)
PLACE_DROP_M = 0.008        # the object is released this far above the surface's top
STRAIGHT_SPEED = 0.1        # m/s of the gripper along the approach, descend and retreat lines
CLOSE_S, OPEN_S, DWELL_S = 0.7, 1.5, 0.3  # OPEN_S: opened in 0.5 s, a finger dragged a stacked block 1.5 cm off a 5 cm top
STATUS = {"approach": "reaching", "pre-grasp": "reaching", "straight-line approach": "reaching",
          "close": "grasping", "lift": "grasping", "carry": "carrying", "pre-place": "placing",
          "descend": "placing", "open": "placing", "retreat": "placing", "go": "moving"}


class ManipulationError(ValueError):
    """A pick or place that cannot be done; `exit_code` 2 (not graspable, not a surface, ...) or
    3 (no grasp, placement or motion found)."""

    def __init__(self, message: str, exit_code: int = 3):
        super().__init__(message)
        self.exit_code = exit_code


@dataclass(frozen=True)
class Pick:
    obj: str
    stage: int | None = None
    keep: tuple = ()   # the stage's keep-away constraints on the base (KEEP_RELATIONS)


@dataclass(frozen=True)
class Place:
    obj: str
    goal: pl.PlacementGoal
    stage: int | None = None
    keep: tuple = ()


@dataclass(frozen=True)
class Go:
    """A stage that asks the base for something (SPEC 4 base relations), carrying what is held."""

    constraints: tuple
    stage: int | None = None
    keep: tuple = ()


BASE_RELATIONS = ("proximity", "half_plane_x", "half_plane_y", "orientation")
GO_MARGIN_M = 0.05   # a base goal sits this far inside each relation's threshold (degrees: 3)
KEEP_MARGIN_M = 0.05  # a kept-away object: every planned base point stays this far beyond its distance


def is_keep_away(c) -> bool:
    """A stage's "without going near X" / "stay D from X" (SPEC 9.6): proximity(base, X, path,
    inverted), which a pick, place or go plans around (every base point of the stage's motion)."""
    return c.relation == "proximity" and c.parent == "base" and c.window == "path" and c.expression == "inverted"


@dataclass
class Phase:
    name: str
    t0: float
    t1: float
    stage: int | None = None
    obj: str | None = None

    @property
    def status(self) -> str:
        return STATUS.get(self.name, "moving")

    def to_json(self) -> dict:
        return {"phase": self.name, "status": self.status, "t0": round(self.t0, 3), "t1": round(self.t1, 3),
                **({"stage": self.stage} if self.stage is not None else {}),
                **({"object": self.obj} if self.obj else {})}


@dataclass
class ManipulationResult(PlanResult):
    """A PlanResult whose trajectory also commands the fingers, with its phases and choices."""

    phases: list[Phase] = field(default_factory=list)
    grasps: dict[str, str] = field(default_factory=dict)            # object -> grasp kind used
    placements: dict[str, tuple] = field(default_factory=dict)      # object -> (x, y, yaw, bottom z, surface)
    held_intervals: dict[str, tuple] = field(default_factory=dict)  # object -> (X_OG, closed at, opened at)

    def phase_at(self, t: float) -> Phase | None:
        for p in self.phases:
            if p.t0 - 1e-9 <= t < p.t1:
                return p
        return self.phases[-1] if self.phases and t >= self.phases[-1].t1 else None

    def to_json(self) -> dict:
        out = super().to_json()
        out["phases"] = [p.to_json() for p in self.phases]
        if self.grasps:
            out["grasps"] = dict(self.grasps)
        if self.placements:
            out["placements"] = {n: {"pose": [round(v, 4) for v in p[:3]], "bottom_z": round(p[3], 4),
                                     "surface": p[4]} for n, p in self.placements.items()}
        return out


# -- the world as the plan goes ---------------------------------------------------------------

@dataclass
class _State:
    """Objects (pose, bottom height, support), what the gripper holds, the robot's q."""

    objects: dict           # name -> scene object (pose updated as the plan moves it)
    bottoms: dict[str, float]
    supports: dict[str, str]  # name -> what it rests on ("floor")
    q: np.ndarray
    held: str | None = None
    X_GO: RigidTransform | None = None
    grasp: gr.Grasp | None = None
    last_surface: str | None = None
    keep: tuple = ()          # (constraint, WorldObject) the current step's base stays away from


class _Plant:
    """A planning plant of the current state with per-phase collision filters and queries."""

    def __init__(self, robot: str, st: _State, attached: bool):
        objs = list(st.objects.values())
        att = {st.held: st.X_GO} if attached and st.held else None
        self.pp = build_planning_plant(robot, objs, attached=att, heights=dict(st.bottoms))
        self.plant = self.pp.plant
        self.ctx = self.pp.plant_context
        self.sg_ctx = self.pp.scene_graph.GetMyMutableContextFromRoot(self.pp.context)
        self.names = _joint_names(self.plant)
        self.G = self.plant.GetFrameByName("gripper", self.pp.robot_instance)
        self.robot_geoms = self.pp.robot_geometries()
        self.holding = att is not None
        self.keep = st.keep
        self._base = [self.names.index(n) for n in ("base_x", "base_y", "base_yaw")] if st.keep else None

    def ignore(self, a: list, b: list) -> None:
        if a and b:
            self.pp.scene_graph.collision_filter_manager(self.sg_ctx).Apply(
                CollisionFilterDeclaration().ExcludeBetween(GeometrySet(a), GeometrySet(b)))

    def geoms(self, name: str) -> list:
        return self.pp.object_geometries(name)

    def X_WG(self, q) -> RigidTransform:
        self.plant.SetPositions(self.ctx, q)
        return self.G.CalcPoseInWorld(self.ctx)

    def clearance(self, q, cap: float = 0.1) -> tuple[float, str]:
        """Smallest signed distance of any unfiltered pair at q (capped) and the pair's names.

        A kept-away object counts as an obstacle: its margin (how far the base point is beyond
        the stage's distance, less KEEP_MARGIN_M) is offset so that it passes the travel clearance
        exactly when the base keeps KEEP_MARGIN_M beyond that distance."""
        self.plant.SetPositions(self.ctx, q)
        query = self.plant.get_geometry_query_input_port().Eval(self.ctx)
        best, who = cap, ""
        for p in query.ComputeSignedDistancePairwiseClosestPoints(cap):
            if p.distance < best:
                best = p.distance
                inspector = query.inspector()
                who = " and ".join(self.plant.GetBodyFromFrameId(inspector.GetFrameId(g)).name()
                                   for g in (p.id_A, p.id_B))
        for c, obj in self.keep:
            m = self.keep_margin(q, c, obj) + TRAVEL_CLEARANCE_M
            if m < best:
                best, who = m, f"base and {c.child} (kept {c.bound:.2f} m away)"
        return best, who

    def keep_margin(self, q, c, obj) -> float:
        """How far the base point of q is beyond c's distance from obj, less KEEP_MARGIN_M."""
        from drake_dcg.planning import relations as rel

        ix, iy, iyaw = self._base
        base = (float(q[ix]), float(q[iy]), float(q[iyaw]))
        return rel.spec_margin(c, base=base, gripper=(base[0], base[1], 0.0), obj=obj) - KEEP_MARGIN_M

    def keeps_away(self, q) -> bool:
        return all(self.keep_margin(q, c, obj) >= 0.0 for c, obj in self.keep)


def _joint_names(plant) -> list[str]:
    names = [""] * plant.num_positions()
    for ji in plant.GetJointIndices():
        j = plant.get_joint(ji)
        for k in range(j.num_positions()):
            names[j.position_start() + k] = j.name()
    return names


# -- inverse kinematics --------------------------------------------------------------------------

def _snopt() -> SolverOptions:
    o = SolverOptions()
    sid = SnoptSolver.id()
    o.SetOption(sid, "Major iterations limit", 200)
    o.SetOption(sid, "Major feasibility tolerance", 1e-5)
    o.SetOption(sid, "Major optimality tolerance", 1e-3)
    return o


def _straight_line(P: "_Plant", X_from: RigidTransform, X_to: RigidTransform, q_start: np.ndarray,
                   fixed: dict[int, float], steps: int) -> list | None:
    """The arm's configurations along a straight gripper path from X_from to X_to (orientation
    kept), each IK seeded by the last: the pre-grasp approach and the placing descent. None when
    a step leaves the arm's reach."""
    out, prev = [], q_start
    for k in range(1, steps + 1):
        X = RigidTransform(X_from.rotation(), X_from.translation() + (X_to.translation() - X_from.translation()) * k / steps)
        q = _ik(P, X, prev, fixed=fixed, clearance=ARM_CLEARANCE_M, nominal=prev)
        if q is None:
            return None
        out.append(q)
        prev = q
    return out


def _ik(P: _Plant, X_WG: RigidTransform, seed: np.ndarray, *, fixed: dict[int, float], clearance: float,
        nominal: np.ndarray, base_target=None, pos_tol=0.002, rot_tol: float = 0.03, pos_upper=None,
        base_weight: float = 1.0):
    """A configuration putting the gripper at X_WG, or None. `fixed`: q index -> value; `pos_tol`
    (a number or per axis) below the target, `pos_upper` above it (default the same)."""
    ik = InverseKinematics(P.plant, P.ctx, with_joint_limits=True)
    q = ik.q()
    prog = ik.get_mutable_prog()
    p = X_WG.translation()
    lo = np.broadcast_to(np.asarray(pos_tol, float), (3,))
    hi = lo if pos_upper is None else np.broadcast_to(np.asarray(pos_upper, float), (3,))
    ik.AddPositionConstraint(P.G, np.zeros(3), P.plant.world_frame(), p - lo, p + hi)
    ik.AddOrientationConstraint(P.G, RotationMatrix(), P.plant.world_frame(), X_WG.rotation(), rot_tol)
    for i, v in fixed.items():
        prog.AddBoundingBoxConstraint(v, v, q[i])
    if clearance > 0:
        ik.AddMinimumDistanceLowerBoundConstraint(clearance, clearance + 0.05)
    W = np.ones(len(seed))
    for i, n in enumerate(P.names):
        if n in ("base_x", "base_y", "base_yaw"):
            W[i] = 0.02
    prog.AddQuadraticErrorCost(np.diag(W), nominal, q)
    if base_target is not None:
        for i, n in enumerate(P.names):
            if n in ("base_x", "base_y") and i not in fixed:
                prog.AddQuadraticErrorCost(np.eye(1) * base_weight, [base_target[0 if n == "base_x" else 1]], [q[i]])
    seed = np.clip(seed, P.plant.GetPositionLowerLimits(), P.plant.GetPositionUpperLimits())
    for i, v in fixed.items():
        seed[i] = v
    result = SnoptSolver().Solve(prog, seed, _snopt())
    if not result.is_success() and result.GetInfeasibleConstraintNames(prog, 1e-4):
        return None
    return np.asarray(result.GetSolution(q))


# -- the planner ------------------------------------------------------------------------------------

class _Builder:
    """Accumulates joint-space waypoints with their durations, finger commands and phases."""

    def __init__(self, q0: np.ndarray, names: list[str]):
        self.names = names
        self.times = [0.0]
        self.qs = [np.array(q0, float)]
        self.phases: list[Phase] = []
        self.finger_idx = [names.index(f) for f in FINGERS]

    @property
    def t(self) -> float:
        return self.times[-1]

    def add(self, q, duration: float, phase: str, stage=None, obj=None, squeeze: bool | None = None) -> None:
        q = np.array(q, float)
        t0 = self.t
        self.times.append(t0 + max(duration, 0.05))
        self.qs.append(q)
        if self.phases and self.phases[-1].name == phase and self.phases[-1].stage == stage:
            self.phases[-1].t1 = self.t
        else:
            self.phases.append(Phase(phase, t0, self.t, stage, obj))

    def snapshot(self) -> tuple:
        return list(self.times), [q.copy() for q in self.qs], [replace(p) for p in self.phases]

    def restore(self, snap: tuple) -> None:
        times, qs, phases = snap
        self.times, self.qs, self.phases = list(times), [q.copy() for q in qs], [replace(p) for p in phases]

    def trajectory(self):
        Q = np.array(self.qs).T
        return PiecewisePolynomial.CubicHermite(np.array(self.times), Q, np.zeros_like(Q))


def _copy_state(st: _State) -> _State:
    """A copy whose dicts and q can change without touching `st` (the objects are immutable)."""
    return replace(st, objects=dict(st.objects), bottoms=dict(st.bottoms), supports=dict(st.supports),
                   q=np.array(st.q, float))


def _same_grasp(a: gr.Grasp, b: gr.Grasp) -> bool:
    return a.kind == b.kind and np.allclose(a.X_OG.GetAsMatrix4(), b.X_OG.GetAsMatrix4(), atol=1e-6)


def _duration(P: _Plant, qa, qb, speed_fraction: float = 0.6) -> float:
    v = P.plant.GetVelocityUpperLimits()
    d = np.abs(np.asarray(qb) - np.asarray(qa))
    return float(max(0.3, np.max(1.5 * d / (speed_fraction * np.maximum(v, 1e-6)))))


def _check_line(P: _Plant, qa, qb, clearance: float, step_m: float = 0.01) -> tuple[bool, str]:
    """Dense check of the joint-space line qa -> qb (about every `step_m` of the fastest point).

    The line keeps `clearance`, or as much as its closer end has (a base parked beside a table
    for the pre-grasp is nearer than the travel clearance), never less than ARM_CLEARANCE_M."""
    qa, qb = np.asarray(qa), np.asarray(qb)
    ends = min(P.clearance(qa, cap=clearance + 0.02)[0], P.clearance(qb, cap=clearance + 0.02)[0])
    clearance = max(min(clearance, ends), ARM_CLEARANCE_M)
    n = int(max(2, min(400, np.max(np.abs(qb - qa)) / step_m * 1.5)))
    for s in np.linspace(0.0, 1.0, n):
        d, who = P.clearance(qa + s * (qb - qa), cap=clearance + 0.02)
        if d < clearance - 1e-3:
            return False, f"{who} {d:.3f} m apart"
    return True, ""


def _wrap_to(a: float, ref: float) -> float:
    return ref + (a - ref + math.pi) % (2 * math.pi) - math.pi


def _base_seeds(center_xy, robot_xy, reach: float, count: int = 12):
    """Base positions around an object facing it, nearest to the robot first."""
    to_robot = math.atan2(robot_xy[1] - center_xy[1], robot_xy[0] - center_xy[0])
    out = []
    for k in range(count):
        da = (k + 1) // 2 * (2 * math.pi / count) * (1 if k % 2 else -1)
        a = to_robot + da
        x, y = center_xy[0] + reach * math.cos(a), center_xy[1] + reach * math.sin(a)
        out.append((x, y, a + math.pi))
    return out


REACH_M = {"mobile_manipulator": 0.62, "youbot": 0.5}


class ManipulationPlanner:
    """Plans a sequence of Pick / Place steps from a scene's start (see the module docstring)."""

    def __init__(self, scene, *, attempts: int = 6):
        self.scene = scene
        self.robot = scene.robot
        self.attempts = attempts
        self.nominal_map = nominal_positions(scene.robot)
        spec = gr.GRIPPERS[scene.robot]
        self.lift_m, self.pregrasp_m = spec.lift_m, spec.pregrasp_m

    def _start_state(self) -> _State:
        objs = {o.name: o for o in self.scene.objects}
        bottoms = resting_heights(self.scene.objects)
        supports = {o.name: (getattr(o, "rests_on", None) or "floor") for o in self.scene.objects}
        P = _Plant(self.robot, _State(objs, bottoms, supports, np.zeros(0)), attached=False)
        names = P.names
        q = np.zeros(len(names))
        for i, n in enumerate(names):
            if n in self.nominal_map:
                q[i] = self.nominal_map[n]
        pose = self.scene.robot_pose
        for n, v in zip(("base_x", "base_y", "base_yaw"), pose):
            q[names.index(n)] = float(v)
        return _State(objs, bottoms, supports, q)

    def _nominal(self, names, q_base) -> np.ndarray:
        q = np.array(q_base, float)
        for i, n in enumerate(names):
            if n in self.nominal_map:
                q[i] = self.nominal_map[n]
        return q

    def plan(self, steps: Sequence, q_start: np.ndarray | None = None) -> ManipulationResult:
        """Plan `steps` from the scene's start (or from `q_start`, planning-plant joint order).

        A failure after bases were passed over for a keep-away says so: the stage's "without
        going near X" may be what leaves no base that reaches."""
        self._kept_from: set[str] = set()
        try:
            return self._plan(steps, q_start)
        except ManipulationError as e:
            if not self._kept_from:
                raise
            names = ", ".join(sorted(self._kept_from))
            raise ManipulationError(f"{e}; bases that would reach came too near {names}, which the instruction "
                                    f"keeps away from", e.exit_code) from None

    def _plan(self, steps: Sequence, q_start: np.ndarray | None = None) -> ManipulationResult:
        t0 = time.perf_counter()
        st = self._start_state()
        if q_start is not None:
            st.q = np.array(q_start, float)
        P0 = _Plant(self.robot, st, attached=False)
        b = _Builder(st.q, P0.names)
        result = ManipulationResult(True, "", joint_names=list(P0.names))
        stage_ends = []
        held_grasps = {}
        # A place that finds no motion may be one the grasp made impossible (the carrying posture,
        # the youbot's pitch): the pick before it is planned again with another grasp, twice at most.
        steps, implicit = self._with_picks(steps)
        snaps, excluded, first_error = {}, {}, {}
        i = 0
        while i < len(steps):
            step = steps[i]
            st.keep = self._keep_pairs(st, step.keep)
            if isinstance(step, Pick):
                then = next((s.goal.surface for s in steps[i + 1:] if isinstance(s, Place) and s.obj == step.obj), None)
                snaps[i] = (_copy_state(st), b.snapshot(), dict(result.grasps), list(stage_ends), dict(held_grasps))
                try:
                    self._pick(st, b, step, result, then, exclude=excluded.get(i, ()))
                except ManipulationError:
                    if i + 1 in first_error:
                        raise first_error[i + 1] from None
                    raise
            elif isinstance(step, Place):
                try:
                    self._place(st, b, step, result)
                except ManipulationError as e:
                    j = i - 1
                    if (e.exit_code == 3 and j in snaps and isinstance(steps[j], Pick) and steps[j].obj == step.obj
                            and st.grasp is not None and len(excluded.get(j, ())) < 2):
                        first_error.setdefault(i, e)
                        excluded[j] = (*excluded.get(j, ()), st.grasp)
                        st_back, b_back, grasps_back, ends_back, held_back = snaps[j]
                        st.__dict__.update(_copy_state(st_back).__dict__)
                        b.restore(b_back)
                        result.grasps, stage_ends[:], held_grasps = dict(grasps_back), ends_back, dict(held_back)
                        i = j
                        continue
                    raise first_error.get(i, e) from None
            elif isinstance(step, Go):
                self._go(st, b, step)
            else:
                raise TypeError(f"unknown manipulation step {step!r}")
            if i not in implicit:
                stage_ends.append(b.t)
            if st.grasp is not None:
                held_grasps[st.held] = st.grasp.X_OG
            i += 1
        traj = b.trajectory()
        result.trajectory = traj
        result.duration_s = float(traj.end_time())
        result.phases = b.phases
        result.t = np.arange(0.0, float(traj.end_time()) + 1e-9, 0.05)
        result.q = np.array([np.asarray(traj.value(t)).ravel() for t in result.t])
        result.stage_ends = stage_ends if len(stage_ends) >= 2 else []
        result.solve_s = time.perf_counter() - t0
        result.message = "planned " + ", ".join(p.name for p in b.phases)
        for name, X_OG in held_grasps.items():  # closed at the end of "close", opened at the start of "open"
            closes = [p.t1 for p in b.phases if p.name == "close" and p.obj == name]
            opens = [p.t0 for p in b.phases if p.name == "open" and p.obj == name]
            if closes:
                result.held_intervals[name] = (X_OG, closes[0], opens[0] if opens else math.inf)
        return result

    @staticmethod
    def _keep_pairs(st: _State, keep) -> tuple:
        from drake_dcg.world import WorldObject

        return tuple((c, WorldObject(o.name, o.type, o.color, o.size, o.pose))
                     for c in keep for o in [st.objects[c.child]])

    @staticmethod
    def _with_picks(steps) -> tuple[list, set]:
        """The steps with a Pick before each Place of an object not held there (the place's own
        stage; its index is returned as implicit: it ends no stage)."""
        out, implicit, held = [], set(), None
        for step in steps:
            if isinstance(step, Place) and held != step.obj:
                implicit.add(len(out))
                out.append(Pick(step.obj, step.stage, step.keep))
            out.append(step)
            if isinstance(step, Pick):
                held = step.obj
            elif isinstance(step, Place):
                held = None
        return out, implicit

    # -- pick ----------------------------------------------------------------------------

    def _pick(self, st: _State, b: _Builder, step: Pick, result: ManipulationResult,
              then_surface: str | None = None, exclude: tuple = ()) -> None:
        """Pick step.obj up; `then_surface`, where it goes next, ranks the grasps (a grasp's
        pitch stays while the object is carried and placed)."""
        name = step.obj
        if st.held is not None:
            raise ManipulationError(f"cannot pick up {name}: the gripper already holds {st.held}", 2)
        if name not in st.objects:
            raise ManipulationError(f"no object named '{name}' in the scene", 2)
        obj = st.objects[name]
        on_it = [n for n, s in st.supports.items() if s == name]
        if on_it:
            raise ManipulationError(f"cannot pick up {name}: {', '.join(sorted(on_it))} rests on it "
                                    f"(move that first)", 2)
        if tuple(getattr(obj, "velocity", (0.0, 0.0))) != (0.0, 0.0):
            raise ManipulationError(f"cannot pick up {name}: it is moving", 2)
        mass = object_mass(obj.size, obj.type, getattr(obj, "mass", None))
        try:
            gr.check_graspable(self.robot, obj, mass, st.bottoms[name])
        except gr.NotGraspable as e:
            raise ManipulationError(str(e), 2) from None
        X_WO = gr.object_X_WO(obj.pose, st.bottoms[name])
        others = [o for n, o in st.objects.items() if n != name]
        support_top = st.bottoms[name]
        base_xy = self._base_xy(st, b.names)
        place_top = self._surface_top(st, then_surface) if then_surface is not None else None
        candidates = gr.ranked(self.robot, obj, X_WO, others, st.bottoms, support_top, robot_xy=base_xy,
                               place_top=place_top)
        candidates = [c for c in candidates if not any(_same_grasp(c, x) for x in exclude)]
        if not candidates:
            raise ManipulationError(f"no grasp of {name}: the open fingers would touch what stands around it")
        if max(c.reach for c in candidates) <= 0.0:  # the youbot's short arm (reach_map.py): name the heights
            def on(s, top):
                return "the floor" if s == "floor" else f"{s} (its top {top:.2f} m high)"
            goes = f", and on {on(then_surface, place_top)}, where it goes" if place_top is not None else ""
            raise ManipulationError(f"no reachable grasp of {name}: the {self.robot}'s arm holds no grasp both on "
                                    f"{on(st.supports[name], support_top)}, where it rests{goes}")
        P = _Plant(self.robot, st, attached=False)
        PA = _Plant(self.robot, st, attached=False)  # the straight-line approach: the fingers reach around it
        PA.ignore(PA.geoms(name), PA.robot_geoms)
        target = P.geoms(name)
        support = st.supports[name]
        why = []
        for grasp in candidates[: self.attempts]:
            plan = self._try_grasp(P, PA, st, grasp, X_WO, name, target, support)
            if isinstance(plan, str):
                why.append(f"{grasp.kind} grasp: {plan}")
                continue
            self._append(b, plan, step.stage, name)
            q_lift = plan[-1][0]
            st.q = q_lift
            st.held, st.grasp = name, grasp
            st.last_surface = st.supports[name]
            st.X_GO = grasp.X_OG.inverse()
            st.bottoms[name] = st.bottoms[name] + self.lift_m
            result.grasps[name] = grasp.kind
            return
        raise ManipulationError(f"no reachable grasp of {name} ({'; '.join(why[:3])})")

    def _surface_top(self, st: _State, surface: str) -> float:
        if surface == "floor" or surface not in st.objects:
            return 0.0
        return st.bottoms[surface] + float(st.objects[surface].size[2])

    def _here_top(self, st: _State) -> float:
        """Top of the support the last placed object went to (the gripper is over it)."""
        return max([0.0] + [self._surface_top(st, s) for s in (st.last_surface,) if s])

    def _reach_from_base(self, P: _Plant, X_pre: RigidTransform, center_xy, st, names: list[str],
                         q_now: np.ndarray, *, fixed: dict[int, float], count: int = 12,
                         fingers: float | None = None, accept=None, max_accept: int = 4,
                         reach: float | None = None, behind: np.ndarray | None = None):
        """The first IK configuration reaching gripper pose X_pre from a base pose sampled around
        `center_xy` (nearest the robot first), or None: the pre-grasp and the pre-place alike.
        With `accept` (q -> a result, or None to reject q), the first (q, result) it accepts of the
        first `max_accept` configurations found (a base at the edge of the arm's reach may hold the
        pre-grasp but not the grasp), or None. With `behind` (the gripper's horizontal approach
        axis), only bases behind the gripper along it are tried: from a base ahead of it the arm
        wraps round the object and cannot fold back past it afterwards."""
        ix, iy, iyaw = (names.index(n) for n in ("base_x", "base_y", "base_yaw"))
        mapped, reach = reach, REACH_M[self.robot] if reach is None else reach  # a mapped reach holds the base
        for seed_pose in _base_seeds(center_xy, self._base_xy(st, names), reach, count=count):
            if behind is not None and np.dot(np.subtract(center_xy, seed_pose[:2]), behind) < 0.25 * reach:
                continue
            seed = self._nominal(names, q_now)
            seed[ix], seed[iy] = seed_pose[0], seed_pose[1]
            seed[iyaw] = _wrap_to(seed_pose[2], q_now[iyaw])
            if fingers is not None:  # carrying: the fingers stay closed on the held object
                for f in FINGERS:
                    seed[names.index(f)] = fingers
            if P.keep and not P.keeps_away(seed):
                self._kept_from.update(c.child for c, _ in P.keep)
                continue  # a base the stage keeps away from (SPEC 9.6 "without going near X")
            q = _ik(P, X_pre, seed, fixed=fixed, clearance=TRAVEL_CLEARANCE_M, nominal=seed,
                    base_target=seed_pose, base_weight=1.0 if mapped is None else 300.0)
            if q is not None and P.keep and not P.keeps_away(q):
                self._kept_from.update(c.child for c, _ in P.keep)
                continue
            if q is None:
                continue
            if accept is None:
                return q
            out = accept(q)
            if out is not None:
                return q, out
            max_accept -= 1
            if max_accept <= 0:
                return None
        return None

    def _seed_reach(self, grasp: gr.Grasp, X_WG: RigidTransform) -> float | None:
        """How far from the gripper origin a base should stand to hold `grasp` at X_WG: from the
        reach map for a robot with pitched grasps (the youbot), else None (REACH_M)."""
        spec = gr.GRIPPERS[self.robot]
        if not spec.pitches_deg:
            return None
        return reach_ahead(self.robot, (90.0, *spec.pitches_deg), spec.pregrasp_m, round(gr.pitch_deg(grasp)),
                           float(X_WG.translation()[2]))

    def _base_xy(self, st: _State, names) -> tuple[float, float]:
        return float(st.q[names.index("base_x")]), float(st.q[names.index("base_y")])

    def _try_grasp(self, P: _Plant, PA: _Plant, st: _State, grasp: gr.Grasp, X_WO, name: str, target, support):
        """The approach, pre-grasp, straight-line approach, close and lift of `grasp`, or why not.
        P: the planning plant (the travel and the motion to the pre-grasp keep clear of the object
        too); PA: the same with the object's collisions with the robot filtered (the approach)."""
        names = P.names
        ix, iy, iyaw = (names.index(n) for n in ("base_x", "base_y", "base_yaw"))
        fl, fr = (names.index(f) for f in FINGERS)
        X_grasp = grasp.X_WG(X_WO)
        X_pre = grasp.pregrasp_X_WG(X_WO, self.pregrasp_m)
        open_q = {fl: grasp.open_half_m, fr: grasp.open_half_m}
        q_now = st.q
        center = X_WO.translation()[:2]
        reached = []

        def approach(q):  # the straight-line approach, waypoints every 2.5 cm along the axis, base held
            reached.append(q)
            return _straight_line(PA, X_pre, X_grasp, q, {ix: q[ix], iy: q[iy], iyaw: q[iyaw], **open_q}, 4)

        found = self._reach_from_base(P, X_pre, center, st, names, q_now, fixed=open_q, accept=approach,
                                      reach=self._seed_reach(grasp, X_grasp))
        if found is None:
            return ("the straight-line approach leaves the arm's reach" if reached
                    else "no base pose reaches the pre-grasp")
        q_pre, line = found
        base_fixed = {ix: q_pre[ix], iy: q_pre[iy], iyaw: q_pre[iyaw]}
        q_grasp = line[-1]
        # Lift: straight up with the object held (the fingers at the object's width).
        held_half = grasp.width_m / 2
        st_held = replace(st, held=name, X_GO=grasp.X_OG.inverse(), grasp=grasp)
        PH = _Plant(self.robot, st_held, attached=True)
        support_geoms = PH.geoms(support) if support in st.objects else [PH.pp.ground_geometry]
        PH.ignore(PH.geoms(name), support_geoms)
        q_close = q_grasp.copy()
        q_close[fl] = q_close[fr] = held_half
        lift = []
        prev = q_close
        rise = np.array([0.0, 0.0, self.lift_m])
        if grasp.kind == "angled":  # back out along the approach axis (within the arm's reach) as far as rises lift_m
            axis = -X_grasp.rotation().col(2)
            rise = axis * self.lift_m / axis[2]
        for k in (1, 2):
            X = gr.RigidTransform(X_grasp.rotation(), X_grasp.translation() + rise * k / 2)
            q = _ik(PH, X, prev, fixed={**base_fixed, fl: held_half, fr: held_half}, clearance=ARM_CLEARANCE_M,
                    nominal=prev)
            if q is None and grasp.kind == "angled":  # at the arm's reach: the base backs away a little
                q = _ik(PH, X, prev, fixed={fl: held_half, fr: held_half}, clearance=ARM_CLEARANCE_M, nominal=prev)
            if q is None:
                return "no room to lift"
            lift.append(q)
            prev = q
        # The base's travel to the pre-grasp with the arm tucked, then the arm to the pre-grasp.
        min_z = max(self._surface_top(st, st.supports[name]), self._here_top(st)) + 0.12
        # A retry after a slip starts with the fingers around the object: the arm folds away from it
        # with its collisions filtered; otherwise every motion up to the pre-grasp keeps clear of it.
        cap = ARM_CLEARANCE_M + 0.02
        around = P.clearance(q_now, cap)[0] < ARM_CLEARANCE_M <= PA.clearance(q_now, cap)[0]
        travel = self._travel(P, q_now, q_pre, min_z, P_tuck=PA if around else None)
        if isinstance(travel, str):
            return travel
        ok, who = _check_line(P, travel[-1][0], q_pre, ARM_CLEARANCE_M)
        if not ok:
            return f"the arm cannot reach the pre-grasp ({who})"
        plan = list(travel) + [(q_pre, _duration(P, travel[-1][0], q_pre), "pre-grasp")]
        seg = STRAIGHT_SPEED
        for q in line:
            plan.append((q, max(0.25, self.pregrasp_m / len(line) / seg), "straight-line approach"))
        q_sq = q_grasp.copy()
        q_sq[fl] = q_sq[fr] = 0.0  # commanded closed: each finger presses at its effort limit
        plan.append((q_sq, CLOSE_S, "close"))
        plan.append((q_sq, DWELL_S, "close"))
        for q in lift:
            qc = q.copy()
            qc[fl] = qc[fr] = 0.0
            plan.append((qc, max(0.4, self.lift_m / 2 / (seg * 0.7)), "lift"))
        plan[-1] = (plan[-1][0], plan[-1][1], "lift")
        plan.append((plan[-1][0], DWELL_S, "lift"))
        return plan

    def _travel(self, P: _Plant, q_from, q_to, min_z: float = 0.0, P_tuck: _Plant | None = None) -> list | str:
        """Tuck the arm at the start base (or 0.15 / 0.3 m back from it), move the base in a
        straight line, keep the arm tucked.

        Returns [(q, duration, phase)] ending tucked at q_to's base, or why not."""
        names = P.names
        ix, iy, iyaw = (names.index(n) for n in ("base_x", "base_y", "base_yaw"))
        PT = P if P_tuck is None else P_tuck  # the plant the arm folds on (see _try_grasp)

        def tuck_at(q):
            t = self._tucked(PT, q, min_z)
            if isinstance(t, str):
                return t
            ok, who = _check_line(PT, q, t, ARM_CLEARANCE_M)
            return t if ok else f"the arm cannot tuck ({who})"

        tuck = tuck_at(q_from)
        out = []
        if isinstance(tuck, str):
            # Parked close beside a surface, the folding arm (or the torso) would meet it: the base
            # first backs straight away, the arm as it is, and the arm folds there.
            for d in (0.15, 0.3):
                q_back = np.array(q_from, float)
                q_back[ix] -= d * math.cos(q_from[iyaw])
                q_back[iy] -= d * math.sin(q_from[iyaw])
                if not _check_line(PT, q_from, q_back, ARM_CLEARANCE_M)[0]:
                    continue
                tuck_back = tuck_at(q_back)
                if not isinstance(tuck_back, str):
                    out.append((q_back, _duration(P, q_from, q_back), "approach"))
                    q_from, tuck = q_back, tuck_back
                    break
            else:
                return tuck
        q_goal = tuck.copy()
        q_goal[ix], q_goal[iy], q_goal[iyaw] = q_to[ix], q_to[iy], q_to[iyaw]
        if np.max(np.abs(tuck - q_from)) > 1e-4:
            out.append((tuck, _duration(P, q_from, tuck), "approach"))
        if P.clearance(q_goal, cap=ARM_CLEARANCE_M + 0.02)[0] < ARM_CLEARANCE_M:
            # Tucked at the goal's base the arm would meet the surface (the base parks partly under
            # a table top): stop short, unfold the arm there, and drive in with it unfolded.
            for d in (0.35, 0.6):
                short = tuck.copy()
                short[ix] = q_to[ix] - d * math.cos(q_to[iyaw])
                short[iy] = q_to[iy] - d * math.sin(q_to[iyaw])
                short[iyaw] = q_to[iyaw]
                ready = np.array(q_to, float)
                ready[ix], ready[iy] = short[ix], short[iy]
                if not (_check_line(P, short, ready, ARM_CLEARANCE_M)[0]
                        and _check_line(P, ready, q_to, ARM_CLEARANCE_M)[0]):
                    continue
                route = self._route(P, tuck, short)
                if isinstance(route, str):
                    continue
                prev = tuck
                for q in [*route, ready, np.array(q_to, float)]:
                    out.append((q, _duration(P, prev, q), "approach"))
                    prev = q
                return out
            return "the tucked arm meets the surface at the goal and no unfolded drive-in is clear"
        if np.max(np.abs(q_goal - tuck)) > 1e-4:
            route = self._route(P, tuck, q_goal)
            if isinstance(route, str):
                return route
            prev = tuck
            for q in route:
                out.append((q, _duration(P, prev, q), "approach"))
                prev = q
        if not out:
            out.append((q_from, 0.1, "approach"))
        return out

    def _route(self, P: _Plant, q_a, q_b) -> list | str:
        """Base waypoints from q_a to q_b (arm as in q_a): the straight line; else backing 0.35 m
        away from where it stands and driving in to q_b the same way (a base rotating beside a
        table sweeps its corners into it), turning on the way, or in place at either end of the
        middle leg; else a grid detour between those two points."""
        names = P.names
        ix, iy, iyaw = (names.index(n) for n in ("base_x", "base_y", "base_yaw"))
        ok, who = _check_line(P, q_a, q_b, TRAVEL_CLEARANCE_M, step_m=0.02)
        if ok:
            return [q_b]

        def backed(q, d):
            out = np.array(q_a, float)
            out[ix] = q[ix] - d * math.cos(q[iyaw])
            out[iy] = q[iy] - d * math.sin(q[iyaw])
            out[iyaw] = q[iyaw]
            return out

        def turned(q, yaw):
            out = np.array(q, float)
            out[iyaw] = yaw
            return out

        for d in (0.35, 0.6):
            a, b = backed(q_a, d), backed(q_b, d)
            # Turning while it drives sweeps a corner into what it backed away from: else turn in
            # place where it backed to (then drive without turning), or where it drives in from.
            for way in ([a, b], [a, turned(a, q_b[iyaw]), b], [a, turned(b, q_a[iyaw]), b]):
                legs = list(zip([q_a, *way], [*way, q_b]))
                if all(_check_line(P, u, v, TRAVEL_CLEARANCE_M, step_m=0.02)[0] for u, v in legs):
                    return [*way, q_b]
        a, b = backed(q_a, 0.35), backed(q_b, 0.35)
        if _check_line(P, q_a, a, TRAVEL_CLEARANCE_M)[0] and _check_line(P, b, q_b, TRAVEL_CLEARANCE_M)[0]:
            detour = self._detour(P, a, b)
            if detour is not None:
                return [a, *detour, q_b]
        # Where backing away (or driving in backwards) collides, the detour starts (ends) at the base
        # itself; the grid is free at the goal's yaw, so the base also tries turning in place first.
        start = a if _check_line(P, q_a, a, TRAVEL_CLEARANCE_M)[0] else np.array(q_a, float)
        end_backed = _check_line(P, b, q_b, TRAVEL_CLEARANCE_M)[0]
        end = b if end_backed else np.array(q_b, float)
        head = [a] if start is a else []
        for first in ([], [turned(start, q_b[iyaw])]):
            if not first and start is a and end_backed:
                continue  # tried above
            if first and not _check_line(P, start, first[0], TRAVEL_CLEARANCE_M, step_m=0.02)[0]:
                continue
            detour = self._detour(P, first[0] if first else start, end)
            if detour is not None:
                return [*head, *first, *detour, *([q_b] if end_backed else [])]
        return f"no collision-free route for the base ({who})"

    def _tucked(self, P: _Plant, q, min_z: float = 0.0) -> np.ndarray | str:
        """The arm folded over the base (its nominal posture) keeping the gripper's orientation
        relative to the base, so a held object is carried upright; the fingers as they are; the
        gripper origin at least `min_z` high (over the surfaces it leaves and goes to)."""
        names = P.names
        fl, fr = (names.index(f) for f in FINGERS)
        ix, iy, iyaw = (names.index(n) for n in ("base_x", "base_y", "base_yaw"))
        nominal = self._nominal(names, q)
        nominal[fl], nominal[fr] = q[fl], q[fr]
        X_now, X_nom = P.X_WG(q), P.X_WG(nominal)
        p = X_nom.translation().copy()
        if (X_now.rotation().multiply(X_nom.rotation().inverse()).ToAngleAxis().angle() < 0.05
                and p[2] >= min_z):
            return nominal
        fixed = {ix: q[ix], iy: q[iy], iyaw: q[iyaw], fl: q[fl], fr: q[fr]}
        # Near the nominal posture at its height or min_z, keeping the gripper's orientation; else
        # (a short arm, a high surface) lower, at min_z or no lower than the gripper is now: the
        # dense checks of the motion and of the travel then clear it. An empty gripper may turn.
        heights = list(dict.fromkeys([max(p[2], min_z), min_z, min(min_z, X_now.translation()[2])]))
        tries = [(z, 0.05) for z in heights] + ([(z, math.pi) for z in heights] if not P.holding else [])
        for z, rot_tol in tries:
            target = p.copy()
            target[2] = z
            X = RigidTransform(X_now.rotation(), target)
            out = _ik(P, X, nominal, fixed=fixed, clearance=ARM_CLEARANCE_M, nominal=nominal,
                      pos_tol=[0.08, 0.08, 0.0], pos_upper=[0.08, 0.08, 0.15], rot_tol=rot_tol)
            if out is not None:
                return out
        return "no tucked posture keeps the held object upright"

    def _detour(self, P: _Plant, q_a, q_b) -> list | None:
        """Base waypoints around the obstacles (a grid search over the base's free cells)."""
        from drake_dcg.planning import detour

        return detour.base_detour(P, q_a, q_b, clearance=TRAVEL_CLEARANCE_M, check=_check_line)

    def _append(self, b: _Builder, plan, stage, obj) -> None:
        for q, d, phase in plan:
            b.add(q, d, phase, stage, obj)

    # -- go -------------------------------------------------------------------------------

    def _go(self, st: _State, b: _Builder, step: Go) -> None:
        """Drive the base (arm tucked, a held object carried) to a pose meeting the stage's base
        relations: candidates on a grid around the first landmark, nearest the robot first."""
        from drake_dcg.planning import relations as rel
        from drake_dcg.world import WorldObject

        cs = list(step.constraints)
        P = _Plant(self.robot, st, attached=st.held is not None)
        names = P.names
        ix, iy, iyaw = (names.index(n) for n in ("base_x", "base_y", "base_yaw"))
        fl, fr = (names.index(f) for f in FINGERS)
        world = {n: WorldObject(o.name, o.type, o.color, o.size, o.pose) for n, o in st.objects.items()}
        q_from = st.q.copy()
        if st.held is not None:
            q_from[fl] = q_from[fr] = st.grasp.width_m / 2
        min_z = max(self._here_top(st), 0.0) + (float(st.objects[st.held].size[2]) + 0.08 if st.held else 0.12)
        tuck = self._tucked(P, q_from, min_z)
        if isinstance(tuck, str):
            raise ManipulationError(tuck)
        landmark = world[cs[0].child]
        facing = next((world[c.child] for c in cs if c.relation == "orientation"), landmark)
        here = np.array([q_from[ix], q_from[iy]])
        reach = max([c.bound for c in cs if c.relation == "proximity" and c.expression == "active"], default=2.5)
        half = 0.5 * math.hypot(*landmark.size[:2]) + reach + 0.5
        grid = [(landmark.pose[0] + dx, landmark.pose[1] + dy) for dx in np.arange(-half, half + 1e-9, 0.1)
                for dy in np.arange(-half, half + 1e-9, 0.1)]
        grid.sort(key=lambda p: float(np.hypot(p[0] - here[0], p[1] - here[1])))
        why = "no base pose meets " + "; ".join(c.describe() for c in cs)
        tried = 0
        for x, y in grid:
            yaw = math.atan2(facing.pose[1] - y, facing.pose[0] - x)
            if any(c.relation == "orientation" and c.expression == "inverted" for c in cs):
                yaw += math.pi
            base = (x, y, yaw)
            margins = [rel.spec_margin(c, base=base, gripper=(x, y, 0.0), obj=world[c.child]) for c in cs]
            need = [3.0 if c.relation == "orientation" else (0.01 if c.relation.startswith("half") else GO_MARGIN_M)
                    for c in cs]
            if any(m < n for m, n in zip(margins, need)):
                continue
            q_goal = tuck.copy()
            q_goal[ix], q_goal[iy], q_goal[iyaw] = x, y, _wrap_to(yaw, q_from[iyaw])
            if P.clearance(q_goal, cap=TRAVEL_CLEARANCE_M + 0.02)[0] < TRAVEL_CLEARANCE_M:
                continue
            tried += 1
            if tried > 12:
                break
            travel = self._travel(P, q_from, q_goal, min_z)
            if isinstance(travel, str):
                why = travel
                continue
            label = "carry" if st.held else "go"
            for q, d, _ in travel:
                qc = q.copy()
                if st.held is not None:
                    qc[fl] = qc[fr] = 0.0
                b.add(qc, d, label, step.stage, st.held)
            b.add(b.qs[-1], DWELL_S, label, step.stage, st.held)
            st.q = travel[-1][0]
            return
        raise ManipulationError(why)

    # -- place ----------------------------------------------------------------------------

    def _place(self, st: _State, b: _Builder, step: Place, result: ManipulationResult) -> None:
        name = step.obj
        if st.held != name:
            self._pick(st, b, Pick(name, step.stage), result, step.goal.surface)
        obj = st.objects[name]
        goal = step.goal
        surface = goal.surface
        if surface != "floor":
            if surface not in st.objects:
                raise ManipulationError(f"no surface named '{surface}' in the scene", 2)
            if surface == name:
                raise ManipulationError(f"cannot put {name} on itself", 2)
            top = st.bottoms[surface] + float(st.objects[surface].size[2])
            spec = gr.GRIPPERS[self.robot]
            if top > spec.max_surface_m + 1e-9:
                raise ManipulationError(f"{surface}'s top is {top:.2f} m high; this robot places on surfaces "
                                        f"at most {spec.max_surface_m:.2f} m high", 2)
        names = b.names
        base_xy = self._base_xy(st, names)
        candidates = pl.sample(st.objects, st.bottoms, st.supports, name, goal, robot_xy=base_xy)
        if not candidates:
            where = "the floor near the robot" if surface == "floor" else surface
            raise ManipulationError(f"no room on {where} for {name}" + (f" ({goal.describe()})" if goal.extra else ""))
        spec = gr.GRIPPERS[self.robot]
        if spec.pitches_deg:  # the youbot's short arm (reach_map.py): a grasp's pitch it cannot hold there
            top = self._surface_top(st, surface)
            z = top + float(st.grasp.X_OG.translation()[2]) + PLACE_DROP_M
            pitch = round(gr.pitch_deg(st.grasp))
            if reach_score(self.robot, (90.0, *spec.pitches_deg), spec.pregrasp_m, pitch, z) <= 0.0:
                where = "the floor" if surface == "floor" else f"{surface} (its top {top:.2f} m high)"
                raise ManipulationError(f"no reachable placement of {name} on {surface}: the {self.robot}'s arm "
                                        f"cannot hold its grasp ({pitch} degrees below horizontal) above {where}")
        PH = _Plant(self.robot, st, attached=True)
        PD = _Plant(self.robot, st, attached=True)
        PD.ignore(PD.geoms(name), PD.geoms(surface) if surface in st.objects else [PD.pp.ground_geometry])
        why = []
        tried = 0
        for cand in candidates:
            if tried >= 3 * self.attempts:
                break
            tried += 1
            plan = self._try_place(PH, PD, st, cand, name, surface)
            if isinstance(plan, str):
                why.append(plan)
                continue
            self._append(b, plan, step.stage, name)
            st.q = plan[-1][0]
            x, y, yaw, z = cand
            st.objects[name] = replace(obj, pose=(x, y, yaw))
            st.bottoms[name] = z
            st.supports[name] = surface
            st.held, st.X_GO, st.grasp = None, None, None
            st.last_surface = surface
            result.placements[name] = (x, y, yaw, z, surface)
            return
        raise ManipulationError(f"no reachable placement of {name} on {surface} ({'; '.join(sorted(set(why))[:3])})")

    def _try_place(self, PH: _Plant, PD: _Plant, st: _State, cand, name: str, surface: str):
        """The carry, pre-place, descent, release and retreat onto `cand`, or why not. PH: the
        planning plant with the object held; PD: the same with the object free to touch the
        surface (the descent)."""
        names = PH.names
        ix, iy, iyaw = (names.index(n) for n in ("base_x", "base_y", "base_yaw"))
        fl, fr = (names.index(f) for f in FINGERS)
        x, y, yaw, z = cand
        X_WO = gr.object_X_WO((x, y, yaw), z + PLACE_DROP_M)
        X_place = X_WO @ st.grasp.X_OG
        rise = np.array([0.0, 0.0, self.lift_m + 0.02])
        if st.grasp.kind == "angled":  # come in along the approach axis, as the pick did
            rise = -X_place.rotation().col(2) * self.pregrasp_m
        X_pre = RigidTransform(X_place.rotation(), X_place.translation() + rise)
        q_now = st.q
        held_half = st.grasp.width_m / 2
        hold = {fl: held_half, fr: held_half}
        reached = []

        def descent(q):  # straight down onto the surface (the held object may touch it at the bottom)
            reached.append(q)
            return _straight_line(PD, X_pre, X_place, q, {ix: q[ix], iy: q[iy], iyaw: q[iyaw], **hold}, 3)

        axis = X_place.rotation().col(2)
        behind = axis[:2] / np.linalg.norm(axis[:2]) if np.linalg.norm(axis[:2]) > 0.7 else None  # a side grasp
        found = self._reach_from_base(PH, X_pre, (x, y), st, names, q_now, fixed=hold, count=8,
                                      fingers=held_half, accept=descent, reach=self._seed_reach(st.grasp, X_place),
                                      behind=behind)
        if found is None and behind is not None:  # no base behind it: any base, as before
            found = self._reach_from_base(PH, X_pre, (x, y), st, names, q_now, fixed=hold, count=8,
                                          fingers=held_half, accept=descent,
                                          reach=self._seed_reach(st.grasp, X_place))
        if found is None:
            return "the descent leaves the arm's reach" if reached else "no base pose reaches above the placement"
        q_pre, down = found
        base_fixed = {ix: q_pre[ix], iy: q_pre[iy], iyaw: q_pre[iyaw]}
        q_start = q_now.copy()
        q_start[fl] = q_start[fr] = held_half
        hang = float(st.objects[name].size[2]) + 0.03  # held object's reach below the gripper origin
        min_z = max(self._surface_top(st, surface), st.bottoms[name] - self.lift_m) + hang + 0.05
        travel = self._travel(PH, q_start, q_pre, min_z)
        if isinstance(travel, str):
            return travel
        ok, who = _check_line(PH, travel[-1][0], q_pre, ARM_CLEARANCE_M)
        if not ok:
            return f"the arm cannot reach above the placement ({who})"
        q_place = down[-1]
        # Retreat: back along the gripper's approach axis with the fingers open (object left behind).
        open_half = st.grasp.open_half_m
        st_free = replace(st, held=None, X_GO=None, grasp=None,
                          objects={**st.objects, name: replace(st.objects[name], pose=(x, y, yaw))},
                          bottoms={**st.bottoms, name: z})
        PF = _Plant(self.robot, st_free, attached=False)
        PF.ignore(PF.geoms(name), PF.robot_geoms)
        X_back = X_place @ RigidTransform([0.0, 0.0, -self.pregrasp_m])
        q_open = q_place.copy()
        q_open[fl] = q_open[fr] = open_half
        q_back = _ik(PF, X_back, q_open, fixed={**base_fixed, fl: open_half, fr: open_half},
                     clearance=ARM_CLEARANCE_M, nominal=q_open)
        if q_back is None:
            return "no room to retreat"
        plan = []
        for q, d, phase in travel:
            qc = q.copy()
            qc[fl] = qc[fr] = 0.0
            plan.append((qc, d, "carry"))
        qc = q_pre.copy()
        qc[fl] = qc[fr] = 0.0
        plan.append((qc, _duration(PH, travel[-1][0], q_pre), "pre-place"))
        plan.append((qc, DWELL_S, "pre-place"))
        for q in down:
            qc = q.copy()
            qc[fl] = qc[fr] = 0.0
            plan.append((qc, max(0.35, float(np.linalg.norm(rise)) / 3 / (STRAIGHT_SPEED * 0.7)), "descend"))
        plan.append((plan[-1][0], DWELL_S, "descend"))
        plan.append((q_open, OPEN_S, "open"))
        plan.append((q_open, DWELL_S, "open"))
        plan.append((q_back, max(0.6, self.pregrasp_m / STRAIGHT_SPEED), "retreat"))
        return plan


# -- constraint sets to steps -------------------------------------------------------------------

def is_manipulation_set(constraints) -> bool:
    from drake_dcg.symbols import MANIPULATION_RELATIONS, is_object_parent

    return any(c.relation in MANIPULATION_RELATIONS or is_object_parent(c.parent) for c in constraints)


def steps_from_constraints(constraints, scene) -> list:
    """The Pick / Place steps a SPEC 9.8 set asks for, stage by stage (ManipulationError otherwise).

    Per stage: holding(gripper, X, terminal) picks X up; on(X, Y) places X on Y; proximity(X, Y)
    with X an object places X within the bound of Y on the surface Y rests on (on(X, S) in the same
    stage names the surface). holding(gripper, X, path) asks that X stay held: the plan carries it.
    proximity(base, Z, path, inverted) ("without going near Z") rides on the stage's steps as
    `keep`: every base point the stage plans stays KEEP_MARGIN_M beyond its distance from Z.
    """
    from drake_dcg.symbols import FLOOR, is_object_parent

    by_stage: dict[int, list] = {}
    for c in constraints:
        if c.is_implicit_collision:
            continue
        by_stage.setdefault(c.stage or 1, []).append(c)
    supports = {o.name: (getattr(o, "rests_on", None) or FLOOR) for o in scene.objects}
    steps, held = [], None
    for k in sorted(by_stage):
        cs = by_stage[k]
        stage = k if len(by_stage) >= 2 else None
        where = f" in stage {k}" if stage else ""
        picks = sorted({c.child for c in cs if c.relation == "holding" and c.window == "terminal"})
        keeps = sorted({c.child for c in cs if c.relation == "holding" and c.window == "path"})
        ons = [c for c in cs if c.relation == "on"]
        nears = [c for c in cs if c.relation == "proximity" and is_object_parent(c.parent)]
        regions = [c for c in cs if c.relation in ("side", "between") and is_object_parent(c.parent)]
        keep = tuple(c for c in cs if is_keep_away(c))
        others = [c for c in cs if c not in ons and c not in nears and c not in regions and c.relation != "holding"
                  and c not in keep]
        unsupported = [c for c in others if is_object_parent(c.parent)]
        if unsupported:
            raise ManipulationError(f"the manipulation planner cannot place by {unsupported[0].describe()}{where} "
                                    f"yet (it places on a surface and near an object)", 3)
        base_goal = [c for c in others if c.parent == "base" and c.relation in BASE_RELATIONS
                     and c.window == "terminal"]
        rest = [c for c in others if c not in base_goal]
        if rest:
            raise ManipulationError(f"the manipulation planner does not yet combine a pick or place with "
                                    f"{rest[0].describe()}{where}", 3)
        placed = sorted({c.parent for c in ons} | {c.parent for c in nears} | {c.parent for c in regions})
        moved = sorted(set(picks) | set(placed))
        if len(moved) > 1:
            raise ManipulationError(f"two objects in one stage{where} ({', '.join(moved)}): the gripper holds one", 2)
        for x in keeps:
            if held != x and x not in picks:
                raise ManipulationError(f"{x} must stay held{where} but no earlier stage picks it up", 3)
        if picks and placed:
            raise ManipulationError(f"{picks[0]} is both held and put down at the end of the same stage{where}", 3)
        if base_goal and (picks or placed):
            raise ManipulationError(f"the manipulation planner does not yet combine a pick or place with "
                                    f"{base_goal[0].describe()}{where}", 3)
        if base_goal:
            steps.append(Go(tuple(base_goal), stage, keep))
            continue
        if picks:
            if held is not None and held != picks[0]:
                raise ManipulationError(f"cannot pick up {picks[0]}{where}: the gripper still holds {held}", 2)
            if held != picks[0]:
                steps.append(Pick(picks[0], stage, keep))
            held = picks[0]
        elif placed:
            x = placed[0]
            near = nears[0] if nears else None
            landmark = near.child if near else (regions[0].child if regions else None)
            surface = ons[0].child if ons else (supports.get(landmark, FLOOR) if landmark else FLOOR)
            if near is not None and near.expression != "active":
                raise ManipulationError(f"the manipulation planner places near an object, not away from it "
                                        f"({near.describe()})", 3)
            goal = pl.PlacementGoal(surface, near.child if near else None,
                                    float(near.bound) if near else pl.NEAR_DEFAULT_M, regions=tuple(regions),
                                    start_xy=tuple(float(v) for v in scene.robot_pose[:2]))
            steps.append(Place(x, goal, stage, keep))
            held = None
        elif not keeps:
            raise ManipulationError(f"stage {k} asks for nothing the manipulation planner can do", 3)
    return steps
