"""Constraint sets to motions: IK goal, KinematicTrajectoryOptimization, dense check.

Pipeline (one attempt per seed, stopping at the first motion that passes):
1. conflicts first (`conflicts.find_plan_conflicts`): nothing is planned for a
   set with no admissible state;
2. a terminal configuration by `InverseKinematics`: the terminal relations
   (and path relations, the end being on the path), collision avoidance,
   base in the workspace, a posture cost toward the robot's comfortable arm;
3. `KinematicTrajectoryOptimization` from the start, seeded with the straight
   line to the IK goal: minimum duration plus a small path-length cost,
   velocity / acceleration limits, terminal relations at s = 1, path
   relations at sampled s; solved without collisions, then again with
   minimum-distance constraints at many s seeded with the first answer. When
   a grid search (Dijkstra over the base's free cells) finds that the straight
   line is blocked, the detour seeds the solve instead;
4. a dense check of hundreds of samples with SPEC's own thresholds; where it
   fails between the sampled s, constraints are added at those s and the
   problem re-solved warm (a few rounds), then the next seed is tried.
A set that already holds at the start gives a motion that stays put.

Giving up is decided by counts, never by the clock, so the same input gives the
same verdict on an idle and on a loaded machine: IK seeds (`max_attempts` that
reach a terminal configuration), SNOPT's iteration limits, and a work budget of
`max_solves` SNOPT runs per goal (`_Budget`). Wall-clock time is only a safety
net (`time_budget_s`, far above what the work budget costs here); when it
trips, the failure says so. There is no randomness: seeds are computed from
the scene and the set.

Moving objects (`prediction`): the duration is a decision variable, so base
relations to a moving object (proximity, half-planes) and the base's clearance
from moving objects are written exactly in time (object at s * duration, the
terminal ones at duration + settle time, when the motion is judged). Relations
encoded on the plant (gripper, orientation, contact) use the object predicted
at a time T: solved once free, then with the duration fixed at T. Known
limit: reaching or touching a moving object with the gripper often fails
(the arm is not kept clear of the object as it glides in the last instants).
"""
from __future__ import annotations

import math
import os
import re
import sys
import time
from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np
from pydrake.math import BsplineBasis, KnotVectorType
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.planning import KinematicTrajectoryOptimization
from pydrake.solvers import LinearEqualityConstraint, SnoptSolver, SolverOptions
from pydrake.trajectories import BsplineTrajectory, CompositeTrajectory

from drake_dcg import spatial
from drake_dcg.planning import prediction, relations as rel, relevance
from drake_dcg.planning.conflicts import Conflict, check_children, find_plan_conflicts, find_staged_conflicts
from drake_dcg.scene.build import build_planning_plant
from drake_dcg.scene.models import nominal_positions
from drake_dcg.scene.schema import ROBOT_FOOTPRINTS
from drake_dcg.symbols import Constraint, stage_constraints, stages_of
from drake_dcg.world import WorldModel


@dataclass
class PlannerOptions:
    """Knobs of the planner; defaults measured on the dev cases."""

    margins: rel.Margins = field(default_factory=rel.Margins)
    num_control_points: int = 10
    collision_samples: int = 30       # s samples carrying the minimum-distance constraint
    path_samples: int = 20            # s samples carrying path-window relations
    dense_samples: int = 300          # samples of the final check
    max_attempts: int = 4             # IK seeds that reach a terminal configuration, tried before giving up
    max_solves: int = 150             # SNOPT runs (IK and trajectory) one goal may spend: the work budget
    velocity_fraction: float = 0.9    # of the model's velocity limits
    base_acceleration: float = 1.0    # m/s^2 (and rad/s^2 for yaw)
    arm_acceleration: float = 2.0     # rad/s^2 (m/s^2 for prismatic arm joints)
    min_duration_s: float = 0.5
    max_duration_s: float = 40.0
    duration_weight: float = 1.0
    path_length_weight: float = 0.1
    snopt_time_limit_s: float = 30.0  # CPU-time safety net per solve (the bundled SNOPT 7.4 ignores it)
    time_budget_s: float = 300.0      # wall-clock safety net per goal; counts decide (docs/semantics.md)
    accept_tol: float = 1e-2          # constraint violation accepted from the optimiser before the dense check
    refinements: int = 2              # re-solves with constraints added where the dense check failed
    grid_step_m: float = 0.1          # resolution of the detour search that seeds a second try
    snopt_major_iterations: int = 150
    settle_s: float = 0.5             # the motion is judged this long after it ends (moving objects keep going)
    stage_dwell_s: float = 0.3        # staged sets: the robot rests this long at each stage's end, t_k after it
    two_stage: bool = True            # solve without collisions first (STYLE.md)
    lookahead: bool = True            # staged sets: choose every stage's goal with the later stages in view
    predict_motion: bool = True       # False: plan as if every object stood still (for comparisons)


@dataclass
class PlanResult:
    """What `plan` found: a trajectory over the planning plant's q, or why not."""

    success: bool
    message: str
    trajectory: object | None = None          # a Drake BsplineTrajectory in seconds over q
    t: np.ndarray | None = None               # samples of the trajectory
    q: np.ndarray | None = None               # (N, nq)
    joint_names: list[str] = field(default_factory=list)   # one name per q entry
    duration_s: float = 0.0
    solve_s: float = 0.0
    solve_cpu_s: float = 0.0                  # CPU seconds of this process (a loaded machine leaves it be)
    infeasible: list[str] = field(default_factory=list)
    conflicts: list[Conflict] = field(default_factory=list)
    check: dict = field(default_factory=dict)  # constraint describe() -> worst SPEC margin on the plan
    predicted_at_s: float | None = None
    constraints: tuple[Constraint, ...] = ()  # the set planned for (replanning needs it)
    # Staged sets (SPEC 8.2): t_1 .. t_K on the plan's clock (t_K its motion's end) and each stage's result.
    stage_ends: list[float] = field(default_factory=list)
    stages: list["PlanResult"] = field(default_factory=list)
    failed_stage: int | None = None
    end_pose: tuple[float, float, float] | None = None      # base (x, y, yaw) at the end of the motion
    end_gripper: tuple[float, float, float] | None = None   # gripper origin at the end
    holds_at_start: bool = False  # the set already held where the robot was: the motion stays put

    def to_json(self) -> dict:
        out = {"success": bool(self.success), "solve_s": round(float(self.solve_s), 4),
               "duration_s": round(float(self.duration_s), 4)}
        if not self.success:
            out["message"] = self.message
        if self.stages:
            out["stages"] = [{"stage": k, "success": bool(r.success), "solve_s": round(float(r.solve_s), 4),
                              "duration_s": round(float(r.duration_s), 4)} for k, r in enumerate(self.stages, 1)]
        return out

    def __getstate__(self):
        # A staged plan's CompositeTrajectory does not pickle (alternatives are planned in worker
        # processes): carry its B-spline segments and join them again on arrival.
        state = dict(self.__dict__)
        if isinstance(self.trajectory, CompositeTrajectory):
            state["trajectory"] = ("composite", [self.trajectory.segment(i).Clone()
                                                 for i in range(self.trajectory.get_number_of_segments())])
        return state

    def __setstate__(self, state):
        traj = state.get("trajectory")
        if isinstance(traj, tuple) and traj and traj[0] == "composite":
            state["trajectory"] = CompositeTrajectory(traj[1])
        self.__dict__.update(state)

    def positions(self, t: float) -> np.ndarray:
        tt = min(max(t, self.trajectory.start_time()), self.trajectory.end_time())
        return np.asarray(self.trajectory.value(tt)).ravel()


class _Budget:
    """What one goal may spend before the planner gives up.

    The work budget decides: `max_solves` SNOPT runs (IK and trajectory), counted, so whether a
    set plans is the same on an idle and on a loaded machine. The wall clock is a safety net
    only (`time_budget_s`, never reached by the work budget here, docs/semantics.md); when it
    trips, the reason says it was the clock. Checked between attempts, never inside one.
    """

    def __init__(self, options: PlannerOptions):
        self.options = options
        self.solves = 0
        self.started = time.perf_counter()

    def solve(self, prog, guess, options: PlannerOptions):
        """One SNOPT run, counted."""
        self.solves += 1
        return SnoptSolver().Solve(prog, guess, _snopt_options(options))

    def spent(self) -> str | None:
        """Why no further attempt may start (None: it may)."""
        o = self.options
        if self.solves >= o.max_solves:
            return f"gave up after {self.solves} solver runs (the planner's work budget of {o.max_solves})"
        if time.perf_counter() - self.started > o.time_budget_s:
            return (f"planning time budget of {o.time_budget_s:g} s spent (a wall-clock safety net: "
                    f"{self.solves} solver runs took that long)")
        return None


class _Problem:
    """A planning plant for one prediction time with its contexts, indices and encoded relations."""

    def __init__(self, world: WorldModel, constraints: list[Constraint], T_pred: float, options: PlannerOptions,
                 q_start: np.ndarray | None, radii: dict | None = None):
        self.world, self.constraints, self.options = world, constraints, options
        m = options.margins
        self.T_pred = T_pred
        self.moving = set(prediction.moving_names(world))
        self.tworld = prediction.predict_world(world, T_pred + options.settle_s) if self.moving else world
        # Large scenes: the plant holds the objects that can matter (relevance.py); the rest are proven clear.
        pp = build_planning_plant(world.robot, relevance.planning_objects(self.tworld, constraints),
                                  robot_pose=world.robot_pose)
        self.outside = relevance.OutsidePlant(self.tworld, pp.object_instances)
        self.pp = pp
        plant = pp.plant
        self.plant = plant
        self.nq = plant.num_positions()
        self.joint_names = _joint_names(plant)
        self.q0 = plant.GetPositions(pp.plant_context).copy() if q_start is None else np.asarray(q_start, float)
        self.bm = rel.BaseMap.from_plant(plant, pp.plant_context, pp.robot_instance)
        self.gi = rel.GeometryIndex.from_plant(plant, pp.robot_instance, pp.object_instances)
        touched = {c.child for c in constraints if c.relation == "contact" and c.expression == "active"}
        self.touched = touched
        # Context "all": every robot-object pair (terminal state, objects where they will be).
        self.ctx_all = pp.context
        rel.filter_robot_pairs(pp.scene_graph, pp.scene_graph.GetMyMutableContextFromRoot(self.ctx_all), self.gi,
                               keep_objects=set(self.gi.objects))
        for name in touched:
            rel.exclude_pairs(pp.scene_graph, pp.scene_graph.GetMyMutableContextFromRoot(self.ctx_all),
                              self.gi.gripper, self.gi.objects[name])
        # Context "static": moving objects filtered (they are handled by time-indexed base constraints).
        self.ctx_static = pp.diagram.CreateDefaultContext()
        sgc = pp.scene_graph.GetMyMutableContextFromRoot(self.ctx_static)
        rel.filter_robot_pairs(pp.scene_graph, sgc, self.gi, keep_objects=set(self.gi.objects) - self.moving)
        for name in touched:
            rel.exclude_pairs(pp.scene_graph, sgc, self.gi.gripper, self.gi.objects[name])
        self.pc_all = plant.GetMyMutableContextFromRoot(self.ctx_all)
        self.pc_static = plant.GetMyMutableContextFromRoot(self.ctx_static)
        self.pc_scratch = plant.CreateDefaultContext()
        self.gp = rel.GripperPoint(plant, self.pc_scratch, pp.robot_instance)
        self.moving_fp = {n: rel.MovingFootprint(world.object(n), prediction.stop_time(world, n))
                          for n in sorted(self.moving)}
        # Horizontal reach of the robot around the base origin in its nominal posture (base or arm).
        plant.SetPositions(self.pc_scratch, self.nominal_q())
        p_g = plant.GetFrameByName("gripper", pp.robot_instance).CalcPoseInWorld(self.pc_scratch).translation()
        arm_reach = float(np.linalg.norm(p_g[:2] - self.bm.xy(self.nominal_q()))) + 0.06
        self.robot_radius = max(0.5 * math.hypot(*ROBOT_FOOTPRINTS.get(world.robot, (0.62, 0.62))), arm_reach)
        relevance.restrict(self)  # large scenes: optimise against the objects that can matter only
        # Encoded relations.
        self.radii = m.proximity_radii(constraints) if radii is None else radii
        self.narrow = radii is not None  # radii fitted to a narrow goal region (`_fit_radii`)
        self.terminal = []   # (grounded Constraint, Drake constraint on q)
        self.path = []
        self.once = []       # SPEC 9.3: at a waypoint inside the motion (rel.once_waypoint)
        for c in constraints:
            if c.is_implicit_collision or (c.relation == "contact" and c.parent == "robot" and c.expression == "inverted"):
                continue
            encoded = self._encode(c)
            {"terminal": self.terminal, "path": self.path}.get(c.window, self.once).extend((c, e) for e in encoded)
        self.collision_all = rel.collision_avoidance(plant, self.pc_all, m, "robot clear of every object")
        self.collision_static = rel.collision_avoidance(plant, self.pc_static, m,
                                                        "robot clear of every object (standing ones)")
        self.workspace = rel.base_workspace(self.bm, world.workspace)

    # -- encoding -----------------------------------------------------------------
    def _encode(self, c: Constraint) -> list:
        m, o = self.options.margins, self.tworld.object(c.child)
        a = c.expression == "active"
        desc = rel.label(c)
        if c.parent == "base" and c.relation == "proximity":
            return [rel.base_proximity(self.bm, o, a, m, desc, radius=self.radii[c])]
        if c.relation == "half_plane_x":
            return [rel.base_half_plane(self.bm, o, 0, a, m, desc)]
        if c.relation == "half_plane_y":
            return [rel.base_half_plane(self.bm, o, 1, a, m, desc)]
        if c.relation == "orientation":
            return [rel.base_orientation(self.bm, o.center, a, m, desc)]
        if c.relation in ("side", "between"):
            return rel.encode_region(self.bm, c, self.tworld, m, desc)
        if c.relation == "proximity" and c.parent == "gripper":
            return [rel.gripper_proximity(self.gp, o, a, m, desc, radius=self.radii[c])]
        if c.relation == "contact" and a:
            return []  # encoded per attempt (which gripper geometry touches) in contact_constraints
        if c.relation == "contact" and c.parent == "gripper":
            pairs = [(g, h) for g in self.gi.gripper for h in self.gi.objects[c.child]]
            return [rel.no_penetration(self.plant, self.pc_all, p, desc, lower=m.collision_m) for p in pairs]
        spec = rel.registered_relation(c.relation)
        if spec is not None:  # drake_dcg.relations: the relation's own Drake constraints
            return list(spec.drake_constraints(self.bm, c, self.tworld, m, desc))
        raise rel.RelationError(f"no Drake encoding for {c.to_dict()}")

    def contact_constraints(self, attempt: int) -> list:
        """For each active contact: one gripper geometry within [lower, upper] of the object, others not inside."""
        out = []
        m = self.options.margins
        for c in self.constraints:
            if not (c.relation == "contact" and c.expression == "active"):
                continue
            # contact(robot, X) is met by the gripper (a robot body) touching X as well.
            target = self._top_geometry(c.child)
            g = self._touch_geometry(attempt)
            desc = rel.label(c)
            out.append((c, rel.gripper_contact(self.plant, self.pc_all, (g, target), m, desc)))
            for other in self.gi.gripper:
                for h in self.gi.objects[c.child]:
                    if (other, h) != (g, target):
                        out.append((c, rel.no_penetration(self.plant, self.pc_all, (other, h), desc + " (no overlap)",
                                                          lower=0.0)))
        return out

    def _top_geometry(self, name: str):
        insp = self.pp.scene_graph.model_inspector()
        gs = self.gi.objects[name]
        X = [insp.GetPoseInFrame(g).translation()[2] for g in gs]
        return gs[int(np.argmax(X))]

    def _touch_geometry(self, attempt: int):
        """Gripper geometries in order of preference: fingers first, then the palm."""
        insp = self.pp.scene_graph.model_inspector()
        names = [(insp.GetName(g), g) for g in self.gi.gripper]
        fingers = [g for n, g in names if "finger" in n]
        rest = [g for n, g in names if "finger" not in n]
        order = fingers + rest
        return order[attempt % len(order)]

    def moving_clearance(self, times) -> list:
        """Base clear of each moving object at each of the given times."""
        out = []
        r = self.robot_radius + self.options.margins.moving_clearance_m
        for name in sorted(self.moving):
            if name in self.touched:
                continue
            o = self.world.object(name)
            for t in np.atleast_1d(times):
                pose = prediction.predict_pose(self.world, name, float(t))
                out.append(rel.base_clear_of_moving(self.bm, pose, o.size, r,
                                                    f"base clear of moving {name} at t={float(t):.2f} s"))
        return out

    # -- nominal posture, seeds ------------------------------------------------------
    def nominal_q(self) -> np.ndarray:
        q = self.q0.copy()
        for name, v in nominal_positions(self.world.robot).items():
            try:
                j = self.plant.GetJointByName(name, self.pp.robot_instance)
            except RuntimeError:
                continue
            q[j.position_start()] = v
        return q

    def seeds(self) -> list[np.ndarray]:
        """Base poses around the targets of the terminal relations, nearest the start first; with two
        or more facing relations, poses from the grid where the bearings to their objects agree
        come first ("face the red box and face the green box": stand in line with both), and so
        do they in a narrow goal region (few cells, which poses around the targets miss)."""
        grid = self._grid_seeds()
        several_facings = sum(1 for c in self.constraints if c.relation == "orientation" and c.window == "terminal") >= 2
        own = self._target_seeds()
        return grid + own if several_facings or self.narrow else own + grid

    def _grid_seeds(self, count: int = 3) -> list[np.ndarray]:
        """Base poses on the 5 cm grid of `conflicts` where the base relations hold (in a narrow
        region: at the fitted radii), the facing bearings agree best, nearest the start; yaw toward
        (or away from) the faced objects."""
        from drake_dcg.planning.conflicts import _BASE_RELATIONS, _grid_feasible

        base_cs = [c for c in self.constraints if c.parent == "base" and c.relation in _BASE_RELATIONS
                   and c.window != "once"]
        facing = [c for c in base_cs if c.relation == "orientation"]
        if not base_cs:
            return []
        ok, xs, ys = _grid_feasible(self.tworld, base_cs, self.constraints)
        if not ok.any():
            return []
        if self.narrow:  # a narrow region's few cells that meet the fitted radii themselves
            tight = ok & _cells_at_radii(self.tworld, self.constraints, self.radii, base_cs)
            ok = tight if tight.any() else ok
        P = np.stack([xs, ys], axis=-1)[ok]
        bearings = [np.arctan2(self.tworld.object(c.child).center[1] - P[:, 1],
                               self.tworld.object(c.child).center[0] - P[:, 0]) + (0 if c.expression == "active"
                                                                                   else math.pi)
                    for c in facing]
        spread = np.zeros(len(P))
        for i in range(len(bearings)):
            for j in range(i + 1, len(bearings)):
                spread = np.maximum(spread, np.abs(np.angle(np.exp(1j * (bearings[i] - bearings[j])))))
        start = np.array(self.world.robot_pose[:2])
        score = spread + 0.05 * np.linalg.norm(P - start, axis=1)
        qn = self.nominal_q()
        seeds, used = [], []
        for k in np.argsort(score):
            p = P[k]
            if any(np.linalg.norm(p - u) < 0.5 for u in used):
                continue
            used.append(p)
            yaw = (float(np.angle(np.mean([np.exp(1j * b[k]) for b in bearings]))) if bearings
                   else self.world.robot_pose[2])
            seeds.append(self.bm.q_for(p[0], p[1], yaw, qn))
            if len(seeds) == count:
                break
        return seeds

    def _target_seeds(self) -> list[np.ndarray]:
        qn = self.nominal_q()
        targets = [self.tworld.object(c.child) for c in self.constraints if c.window == "terminal"
                   and c.expression == "active" and c.relation in ("proximity", "contact")]
        start = np.array(self.world.robot_pose[:2])
        if not targets:
            far = [self.tworld.object(c.child) for c in self.constraints if c.relation == "proximity"
                   and c.expression == "inverted"]
            if far:
                away = np.mean([start - o.center for o in far], axis=0)
                n = np.linalg.norm(away)
                direction = away / n if n > 1e-6 else np.array([1.0, 0.0])
                seeds = []
                for k, ang in enumerate((0.0, 0.6, -0.6, 1.2)):
                    d = _rot(ang) @ direction
                    center = np.mean([o.center for o in far], axis=0)
                    r = (max(self.radii[c] for c in self.constraints
                             if c.relation == "proximity" and c.expression == "inverted")
                         + 0.6 + max(max(o.size[:2]) for o in far))
                    p = center + r * d
                    seeds.append(self.bm.q_for(p[0], p[1], self.world.robot_pose[2], qn))
                return seeds
            yaw = self.world.robot_pose[2]
            return [self.bm.q_for(start[0], start[1], yaw + d, qn) for d in (0.0, 1.0, -1.0, 2.0)]
        center = np.mean([o.center for o in targets], axis=0)
        away = start - center
        n = np.linalg.norm(away)
        direction = away / n if n > 1e-6 else np.array([-1.0, 0.0])
        reach = max(0.5 * math.hypot(*o.size[:2]) for o in targets)
        # Stand 0.45 m out, or inside a stated ring ("about 1.5 m from X") when there is one.
        names = {o.name for o in targets}
        near = [self.radii[c] for c in self.radii if c.parent == "base" and c.child in names
                and c.expression == "active"]
        far = [self.radii[c] for c in self.radii if c.parent == "base" and c.child in names
               and c.expression == "inverted"]
        offset = 0.45
        if far:
            offset = max(offset, max(far) + 0.1)
        if near:
            offset = min(offset, min(near) - 0.1)
        seeds = []
        for ang in (0.0, 0.7, -0.7, 1.5, -1.5, 2.4, -2.4, math.pi):
            d = _rot(ang) @ direction
            p = center + (reach + offset) * d
            yaw = math.atan2(-d[1], -d[0])
            seeds.append(self.bm.q_for(p[0], p[1], yaw, qn))
        return seeds


def _rot(a: float) -> np.ndarray:
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def _joint_names(plant) -> list[str]:
    names = [""] * plant.num_positions()
    for ji in plant.GetJointIndices():
        j = plant.get_joint(ji)
        for k in range(j.num_positions()):
            names[j.position_start() + k] = j.name() if j.num_positions() == 1 else f"{j.name()}_{k}"
    return names


def _snopt_options(o: PlannerOptions) -> SolverOptions:
    """Iteration limits end a solve. "Time limit" (CPU seconds) is a safety net only; the SNOPT
    7.4 bundled with Drake ignores it (a 1.2 s solve ran through a 0.3 s limit), so a solve
    never depends on the clock."""
    opts = SolverOptions()
    sid = SnoptSolver.id()
    opts.SetOption(sid, "Time limit", float(o.snopt_time_limit_s))
    opts.SetOption(sid, "Major iterations limit", int(o.snopt_major_iterations))
    opts.SetOption(sid, "Iterations limit", 20000)
    opts.SetOption(sid, "Major feasibility tolerance", 1e-5)
    opts.SetOption(sid, "Major optimality tolerance", 1e-3)
    return opts


def _feasible(prog, result, tol: float = 1e-4) -> tuple[bool, list[str]]:
    """SNOPT exit 41 and friends are often feasible: judge by the constraints themselves."""
    if result.is_success():
        return True, []
    names = list(result.GetInfeasibleConstraintNames(prog, tol))
    return (not names), names


_SOLVER_NAMES = {"path position constraint": "joint position limits along the path",
                 "path velocity constraint": "velocity limits along the path",
                 "position constraint": "joint position limits", "velocity constraint": "velocity limits"}


def _readable(name: str) -> str:
    """A constraint name for the user: our labels as they are, Drake's own bound constraints
    ("path position constraint at s=1[0]: 0.0 <= 0.46 <= 0.42") by what they limit."""
    for raw, text in _SOLVER_NAMES.items():
        if name.startswith(raw):
            return text
    # Drake appends "[row]: lower <= value <= upper" (squared distances, cosines): the label says it.
    return re.sub(r"\[\d+\]: .*$", "", name).strip()


# -- the planner -------------------------------------------------------------------------

def plan(world: WorldModel, constraints: Sequence[Constraint], *, options: PlannerOptions | None = None,
         q_start: np.ndarray | None = None, v_start: np.ndarray | None = None) -> PlanResult:
    """Plan a motion of world.robot from its pose in `world` that satisfies `constraints`.

    `q_start` / `v_start` (planning-plant order) start from a measured state
    (replanning); by default the robot starts at rest at world.robot_pose in
    its nominal posture.
    """
    options = options or PlannerOptions()
    t0, c0 = time.perf_counter(), time.process_time()
    if world.start_pose is None:  # SPEC 9.1 / 9.2: `start` and viewer frames stay where this began
        world = replace(world, start_pose=world.robot_pose)
    cs = list(dict.fromkeys(constraints))
    check_children(world, cs)
    unknown = [c for c in cs if c.relation not in rel.ENCODED_RELATIONS]
    if unknown:  # a user-registered relation (symbols.register_relation) the planner cannot encode
        msg = "the planner has no Drake encoding for " + "; ".join(
            f"relation '{c.relation}' in {c.relation}({c.parent}, {c.child}, {c.window}, {c.expression})"
            for c in unknown)
        return PlanResult(False, msg, solve_s=time.perf_counter() - t0, constraints=tuple(cs),
                          infeasible=[msg])
    if not options.predict_motion:
        world = replace(world, objects=tuple(replace(o, velocity=(0.0, 0.0)) for o in world.objects))
    if stages_of(cs) >= 2:
        result = _plan_staged(world, cs, options, q_start, v_start)
    else:
        result = _plan_stage(world, cs, options, q_start, v_start)
    result.solve_s = time.perf_counter() - t0
    result.solve_cpu_s = time.process_time() - c0
    result.constraints = tuple(cs)
    return result


def _no_admissible_state(conflicts: list[Conflict], cs) -> PlanResult:
    msg = "no admissible state: " + " | ".join(str(c) for c in conflicts)
    return PlanResult(False, msg, conflicts=conflicts, infeasible=[n for c in conflicts for n in c.names()],
                      constraints=tuple(cs))


def _plan_stage(world, cs, options, q_start, v_start, *, stage: int | None = None,
                conflicts_checked: bool = False, goal_hint: tuple[float, float, float] | None = None) -> PlanResult:
    """One goal (a single-stage set, or stage `stage` of a staged one from where it begins;
    `goal_hint`: the look-ahead's base goal for it, tried first)."""
    t0, c0 = time.perf_counter(), time.process_time()
    moving = prediction.moving_names(world)
    T_guess = _duration_guess(world, cs)
    tworld = prediction.predict_world(world, T_guess + options.settle_s) if moving else world
    conflicts = find_plan_conflicts(world, cs, terminal_world=tworld, stage=stage)
    if conflicts and moving and find_plan_conflicts(world, cs, terminal_world=world, stage=stage) == []:
        conflicts = []  # only at the guessed end time: the objects may meet the set at another time
    if conflicts:
        return _no_admissible_state(conflicts, cs)
    budget = _Budget(options)
    if not moving:
        result = _plan_at(world, cs, 0.0, options, q_start, v_start, budget=budget, goal_hint=goal_hint)
    else:
        result = _plan_moving(world, cs, T_guess, options, q_start, v_start, budget)
        if not result.success:
            blocker = _blocking_obstacle(world, cs, options, q_start, v_start)
            if blocker:
                result.message = f"{result.message}; {blocker}"
    result.solve_s = time.perf_counter() - t0
    result.solve_cpu_s = time.process_time() - c0
    result.constraints = tuple(cs)
    return result


def _blocking_obstacle(world, cs, options, q_start, v_start) -> str | None:
    """Why a set with moving objects failed, in words: plan again without the moving objects no
    constraint names (obstacles); when that plans, name the first obstacle that crosses the
    motion and when, as predicted ("moving cart crosses the motion at t=1.3 s near (1.5, -0.2)")."""
    named = {c.child for c in cs if not c.is_implicit_collision}
    obstacles = [n for n in prediction.moving_names(world) if n not in named]
    if not obstacles:
        return None
    reduced = replace(world, objects=tuple(o for o in world.objects if o.name not in obstacles))
    rest = [c for c in cs if c.child not in obstacles]
    quick = replace(options, max_attempts=2, max_solves=min(options.max_solves, 40))  # a diagnosis, kept short
    try:
        free = _plan_at(reduced, rest, 0.0, quick, q_start, v_start) if not prediction.moving_names(reduced) else \
            _plan_moving(reduced, rest, _duration_guess(reduced, rest), quick, q_start, v_start, _Budget(quick))
    except (ValueError, RuntimeError):
        return None
    if not free.success or free.end_pose is None:
        return None
    radius = 0.5 * math.hypot(*ROBOT_FOOTPRINTS.get(world.robot, (0.62, 0.62)))
    ix, iy = free.joint_names.index("base_x"), free.joint_names.index("base_y")
    for t in np.arange(0.0, free.duration_s + options.settle_s + 1e-9, 0.05):
        q = free.positions(free.trajectory.start_time() + min(t, free.duration_s))
        p = np.array([q[ix], q[iy]])
        wt = prediction.predict_world(world, float(t))
        for name in obstacles:
            o = wt.object(name)
            if o.footprint_distance(p) < radius + options.margins.collision_m:
                return (f"moving {name} crosses the motion at t={t:.1f} s near ({p[0]:.1f}, {p[1]:.1f}), "
                        f"and no motion found keeps clear of it")
    return None


def _plan_staged(world, cs, options, q_start, v_start) -> PlanResult:
    """SPEC 8.2, stage by stage: stage k is planned from where stage k-1 ends (at rest, after a
    dwell of `stage_dwell_s`, at t_(k-1)), with the objects predicted from then on; its terminal
    relations hold at t_k, its path relations over [t_(k-1), t_k]. Conflicts of every stage are
    looked for first (`find_staged_conflicts`); the trajectories are joined in time into one
    `CompositeTrajectory`. docs/semantics.md says why stage by stage and not one problem."""
    K = stages_of(cs)
    moving = prediction.moving_names(world)
    ends_guess = np.cumsum([_duration_guess(world, stage_constraints(cs, k)) + options.stage_dwell_s
                            for k in range(1, K + 1)])
    tworlds = [prediction.predict_world(world, float(t)) for t in ends_guess] if moving else None
    conflicts = find_staged_conflicts(world, cs, terminal_worlds=tworlds)
    if conflicts and moving and find_staged_conflicts(world, cs) == []:
        conflicts = []
    if conflicts:
        return _no_admissible_state(conflicts, cs)
    hints = _lookahead_goals(world, cs, options) if options.lookahead and not moving else [None] * K
    t, q, v, wk = 0.0, q_start, v_start, world
    pieces, ends, stages, check = [], [], [], {}
    for k in range(1, K + 1):
        last = k == K
        opts = options if last else replace(options, settle_s=options.stage_dwell_s)
        r = _plan_stage(wk, stage_constraints(cs, k), opts, q, v, stage=k, goal_hint=hints[k - 1])
        stages.append(r)
        if not r.success:
            return PlanResult(False, f"stage {k} of {K}: {r.message}", conflicts=r.conflicts,
                              infeasible=r.infeasible, joint_names=r.joint_names, stages=stages, failed_stage=k)
        pieces.append(_shifted(r.trajectory, t))
        t += r.duration_s
        q_end = np.asarray(r.trajectory.value(r.trajectory.end_time())).ravel()
        if not last:
            pieces.append(_constant(q_end, t, options.stage_dwell_s))
            t += options.stage_dwell_s
        ends.append(t)
        check.update(r.check)
        wk = replace(prediction.predict_world(world, t) if moving else world,
                     robot_pose=r.end_pose or wk.robot_pose, gripper_position=r.end_gripper)
        q, v = q_end, None
    traj = CompositeTrajectory(pieces)
    ts = np.linspace(0.0, t, max(int(math.ceil(t * 50)), 2) + 1)
    qs = np.array([np.asarray(traj.value(x)).ravel() for x in ts])
    last = stages[-1]
    return PlanResult(True, "ok", traj, ts, qs, last.joint_names, float(t), check=check, stage_ends=ends,
                      stages=stages, end_pose=last.end_pose, end_gripper=last.end_gripper,
                      predicted_at_s=last.predicted_at_s, holds_at_start=all(r.holds_at_start for r in stages))


def _cells_at_radii(world, cs, radii: dict, base_cs=None) -> np.ndarray:
    """Mask over the conflict checker's grid (`conflicts._grid`): where the base relations of `cs`
    (or `base_cs`) hold with proximity at the planning radii `radii` (`conflicts._grid_feasible`,
    its slack taken back so the radii themselves are met)."""
    from drake_dcg.planning.conflicts import GRID_STEP_M, _BASE_RELATIONS, _grid_feasible

    base = [c for c in cs if c.parent == "base" and c.relation in _BASE_RELATIONS] if base_cs is None else base_cs
    tight = []
    for c in base:
        if c.relation == "proximity":
            r = radii[c] - GRID_STEP_M if c.expression == "active" else radii[c] + GRID_STEP_M
            c = replace(c, distance=round(min(max(r, 0.05), 20.0), 3))
        tight.append(c)
    return _grid_feasible(world, tight, cs)[0]


def _fit_radii(world, cs, radii: dict, robot: str, margins: rel.Margins) -> dict:
    """Planning radii for a narrow goal region: when no grid cell the base may occupy meets the base
    relations at their planning radii but some cell meets them at SPEC's own bounds, the base's
    insets shrink (halving, down to none) until one does; otherwise the radii stay as they are."""
    from drake_dcg.planning.conflicts import _BASE_RELATIONS, _grid

    base = [c for c in cs if c.parent == "base" and c.relation in _BASE_RELATIONS]
    if not any(c.relation == "proximity" for c in base):
        return radii
    P = _grid(world)
    grown = 0.5 * math.hypot(*ROBOT_FOOTPRINTS.get(robot, (0.62, 0.62))) + margins.collision_m

    def standable(r: dict) -> bool:  # some cell meets the relations at r and the base fits there
        ok = _cells_at_radii(world, cs, r, base)
        return ok.any() and not spatial.points_near_footprints(P[ok], world.objects, grown).all()

    if standable(radii):
        return radii
    if not standable({c: c.bound for c in radii}):
        return radii  # the region is empty at SPEC's bounds too: nothing to fit
    for f in (0.5, 0.25, 0.125, 0.0):
        fitted = {c: c.bound + f * (r - c.bound) if c.parent == "base" else r for c, r in radii.items()}
        if standable(fitted):
            _debug(f"narrow goal region: planning insets at {f:g} of their default")
            return fitted
    return radii


def _stage_goal_cells(world, cs_k, options, grid) -> np.ndarray:
    """Cells of the free grid where stage k may end: its base relations (terminal and path, the
    end being on the path) at their planning radii (`_cells_at_radii`). A stage with no base
    relation but a gripper one to X ends near X (the base within its default near radius)."""
    from drake_dcg.planning.conflicts import _BASE_RELATIONS

    radii = options.margins.proximity_radii(cs_k)
    base = [c for c in cs_k if c.parent == "base" and c.relation in _BASE_RELATIONS]
    if not base:
        base = [Constraint("proximity", "base", c.child) for c in cs_k if c.parent == "gripper"
                and c.expression == "active" and c.relation in ("proximity", "contact")]
        radii.update(options.margins.proximity_radii(base))
    radii = _fit_radii(world, cs_k, radii, world.robot, options.margins) if base else radii
    ok = _cells_at_radii(world, cs_k, radii, base) if base else np.ones(grid.n, dtype=bool)
    return ok & grid.free


def _lookahead_goals(world, cs, options) -> list:
    """Every stage's base goal (x, y, yaw) chosen with the whole path in view: the cells of each
    stage's admissible set (`_stage_goal_cells`) that make the shortest collision-free base path
    from the start through one cell per stage, in order, on the 5 cm grid (a dynamic programme,
    `gridpath.through_sets`). When some stage's set has no reachable cell, every stage gets None
    (planned as before: each goal nearest where its stage begins)."""
    from drake_dcg.planning import gridpath

    K = stages_of(cs)
    radius = 0.5 * math.hypot(*ROBOT_FOOTPRINTS.get(world.robot, (0.62, 0.62))) + options.margins.collision_m
    grid = gridpath.FreeGrid(world, radius)
    cells = [_stage_goal_cells(world, stage_constraints(cs, k), options, grid) for k in range(1, K + 1)]
    length, chosen = gridpath.through_sets(grid, world.robot_pose[:2], cells)
    if not chosen:
        return [None] * K
    goals = []
    prev = np.array(world.robot_pose[:2], float)
    for k, cell in enumerate(chosen, 1):
        p = grid.P[cell]
        goals.append((float(p[0]), float(p[1]), _goal_yaw(world, stage_constraints(cs, k), p, prev)))
        prev = p
    _debug(f"look-ahead goals {[(round(g[0], 2), round(g[1], 2)) for g in goals]}, "
           f"grid path {length:.2f} m")
    return goals


def _goal_yaw(world, cs_k, p, prev) -> float:
    """A yaw for a look-ahead goal: toward the faced objects (away, inverted), else toward the
    stage's target objects, else along the way from the previous goal."""
    def bearing(name):
        c = world.object(name).center
        return math.atan2(c[1] - p[1], c[0] - p[0])

    facing = [bearing(c.child) + (0.0 if c.expression == "active" else math.pi)
              for c in cs_k if c.relation == "orientation" and c.window == "terminal"]
    if not facing:
        facing = [bearing(c.child) for c in cs_k if c.window == "terminal" and c.expression == "active"
                  and c.relation in ("proximity", "contact")]
    if facing:
        return float(np.angle(np.mean([np.exp(1j * b) for b in facing])))
    d = p - prev
    return float(math.atan2(d[1], d[0])) if np.linalg.norm(d) > 1e-6 else float(world.robot_pose[2])


def _shifted(traj, t0: float):
    """A B-spline trajectory starting at t0 instead of its own start."""
    b = traj.basis()
    basis = BsplineBasis(b.order(), [k - traj.start_time() + t0 for k in b.knots()])
    return BsplineTrajectory(basis, traj.control_points())


def _constant(q: np.ndarray, t0: float, duration: float):
    """q held from t0 for `duration` seconds (a B-spline, so it joins the others)."""
    basis = BsplineBasis(4, 4, KnotVectorType.kClampedUniform, t0, t0 + duration)
    return BsplineTrajectory(basis, [np.asarray(q, float).reshape(-1, 1)] * 4)


def _plan_moving(world, cs, T_guess, options, q_start, v_start, budget: _Budget) -> PlanResult:
    """Moving objects: base relations to them and clearance from them are exact in time inside the
    trajectory optimisation (the duration is a variable). The IK goal, and gripper / orientation /
    contact relations to a moving object, use the object predicted at T: for those the plan is
    re-solved with the duration fixed at the prediction time (T <- the free solve's duration)."""
    T = T_guess
    last = None
    for _ in range(4):
        r = _plan_at(world, cs, T, options, q_start, v_start, budget=budget)
        _debug(f"moving: predicted at {T:.2f} s -> {r.success} {r.duration_s:.2f} s {r.message[:150]}")
        if r.success:
            r.predicted_at_s = T
            if not _needs_prediction_time(world, cs):
                return r
            last = r
            break
        last, T = r, 1.5 * T + 0.5
        if T > options.max_duration_s:
            return last
        if budget.spent():
            return _gave_up(last, budget.spent())
    # Timing exact for relations encoded at a predicted time: fix the duration to the prediction.
    D = last.duration_s
    why = None
    for T_f in (D, D + 0.5, D + 1.5):
        why = budget.spent()
        if why:
            break
        r = _plan_at(world, cs, T_f, options, q_start, v_start, fixed_duration=T_f, budget=budget)
        _debug(f"moving: fixed at {T_f:.2f} s -> {r.success} {r.message[:150]}")
        if r.success:
            r.predicted_at_s = T_f
            return r
    return _gave_up(PlanResult(False, "the motion cannot meet the moving object on time: " + last.message,
                               infeasible=last.infeasible, joint_names=last.joint_names), why)


def _gave_up(result: PlanResult, why: str | None) -> PlanResult:
    """A failure that ran out of budget says so (once); `why` None: it did not."""
    if why and why not in result.message:
        result.message = f"{result.message}; {why}"
    return result


def _needs_prediction_time(world, cs) -> bool:
    """Whether a relation to a moving object is encoded at a predicted time (not exact in time)."""
    moving = set(prediction.moving_names(world))
    return any(c.child in moving and not c.is_implicit_collision
               and not (c.parent == "base" and c.relation in ("proximity", "half_plane_x", "half_plane_y"))
               for c in cs)


def _debug(msg: str) -> None:
    if os.environ.get("DRAKE_DCG_DEBUG_PLANNER"):
        print(f"[planner] {msg}", file=sys.stderr)


def _duration_guess(world: WorldModel, cs) -> float:
    targets = [world.object(c.child) for c in cs if c.window == "terminal" and c.expression == "active"
               and c.relation in ("proximity", "contact")]
    if not targets:
        return 3.0
    d = min(world.distance_from_robot(o.name) for o in targets)
    return 1.5 + max(d - 0.6, 0.0) / 0.8


def _plan_at(world, cs, T_pred, options, q_start, v_start, fixed_duration=None,
             budget: _Budget | None = None, goal_hint: tuple[float, float, float] | None = None,
             radii: dict | None = None) -> PlanResult:
    """`goal_hint` (x, y, yaw): a base goal chosen with later stages in view (`_lookahead_goals`),
    tried first with the IK drawn toward it rather than toward where the stage begins. When no
    seed reaches a terminal configuration, a narrow goal region is tried again with planning
    radii fitted to it (`_fit_radii`; `radii`: those of such a second try)."""
    budget = budget or _Budget(options)
    prob = _Problem(world, cs, T_pred, options, q_start, radii=radii)
    if fixed_duration is None and _holds_at_start(prob, v_start):
        held = _hold_still(prob, options.num_control_points)
        if isinstance(held, PlanResult):
            return _with_end_state(prob, held)
    failures = []
    seeds = prob.seeds()
    hinted = None
    if goal_hint is not None:
        hinted = prob.bm.q_for(goal_hint[0], goal_hint[1], goal_hint[2], prob.nominal_q())
        seeds = [hinted] + seeds
    attempts = 0
    spent = None
    for i, seed in enumerate(seeds):
        if attempts >= options.max_attempts:
            break
        spent = budget.spent()
        if spent:
            break
        q_goal, bad = _solve_ik(prob, seed, i, budget, toward=seed if seed is hinted else None)
        if q_goal is None:
            failures.append(("ik", bad))
            continue
        attempts += 1
        # The straight line may run through an obstacle the optimiser cannot push it off: when a
        # grid search finds the way around, seed along that detour first, then the straight line.
        detour = _grid_seed(prob, q_goal)
        guesses = [detour, None] if detour is not None else [None]
        for guess in guesses:
            out = _solve_trajectory(prob, q_goal, i, v_start, fixed_duration, guess_points=guess, budget=budget,
                                    pin_end_m=_PIN_END_M if goal_hint is not None else None)
            if isinstance(out, PlanResult):
                return _with_end_state(prob, out)
            failures.append(out)
    stage, names = failures[-1] if failures else ("ik", [])
    names = list(dict.fromkeys(_readable(n) for n in names))
    what = "no terminal configuration" if all(f[0] == "ik" for f in failures) else f"trajectory failed ({stage})"
    if what == "no terminal configuration" and radii is None and not spent:
        fitted = _fit_radii(prob.tworld, prob.constraints, prob.radii, world.robot, options.margins)
        if fitted != prob.radii:
            return _plan_at(world, cs, T_pred, options, q_start, v_start, fixed_duration, budget, goal_hint, fitted)
    msg = f"{what}; constraints not met: " + ("; ".join(names) if names else "solver gave up")
    if spent:
        msg = f"{msg}; {spent}"
    return PlanResult(False, msg, infeasible=names, joint_names=prob.joint_names)


def _solve_ik(prob: _Problem, seed: np.ndarray, attempt: int, budget: _Budget | None = None,
              toward: np.ndarray | None = None):
    """A terminal configuration near `seed`, its base drawn toward where the stage begins (or
    toward `toward`'s base position: a look-ahead goal)."""
    o, plant = prob.options, prob.plant
    ik = InverseKinematics(plant, prob.pc_all, with_joint_limits=True)
    q = ik.q()
    prog = ik.get_mutable_prog()
    for _, e in prob.terminal + prob.path:
        prog.AddConstraint(e, q)
    for _, e in prob.contact_constraints(attempt):
        prog.AddConstraint(e, q)
    prog.AddConstraint(prob.collision_all, q)
    prog.AddConstraint(prob.workspace, q)
    if prob.moving:
        T = prob.T_pred
        for e in prob.moving_clearance(np.linspace(T, T + o.settle_s, 4)):
            prog.AddConstraint(e, q)
    qn = prob.nominal_q()
    w = np.ones(prob.nq)
    bm = prob.bm
    w[[bm.ix, bm.iy]] = 0.05
    w[bm.iyaw] = 0.01
    target = qn.copy()
    target[[bm.ix, bm.iy, bm.iyaw]] = prob.q0[[bm.ix, bm.iy, bm.iyaw]]
    if toward is not None:
        target[[bm.ix, bm.iy]] = toward[[bm.ix, bm.iy]]
    prog.AddQuadraticErrorCost(np.diag(w), target, q)
    prog.SetInitialGuess(q, seed)
    _t = time.perf_counter()
    result = (budget or _Budget(o)).solve(prog, seed, o)
    ok, names = _feasible(prog, result)
    _debug(f"ik seed {attempt}: {result.get_solution_result()} {time.perf_counter() - _t:.3f} s")
    if not ok:
        return None, names
    q_goal = result.GetSolution(q)
    # Every relation is periodic in the base yaw: turn the short way round.
    q_goal[bm.iyaw] = prob.q0[bm.iyaw] + math.remainder(q_goal[bm.iyaw] - prob.q0[bm.iyaw], 2 * math.pi)
    return q_goal, []


# A look-ahead stage ends within this of its IK goal's base position: the next stage was chosen
# to start there (a free end drifts to shorten the turn, e.g. toward objects the plant left out).
_PIN_END_M = 0.1


def _solve_trajectory(prob: _Problem, q_goal: np.ndarray, attempt: int, v_start, fixed_duration,
                      guess_points: np.ndarray | None = None, budget: _Budget | None = None,
                      pin_end_m: float | None = None):
    o, plant, nq, bm = prob.options, prob.plant, prob.nq, prob.bm
    n = o.num_control_points
    if (np.abs(q_goal - prob.q0).max() < 1e-2 and (v_start is None or np.linalg.norm(v_start) < 1e-3)
            and not prob.moving and all(e.CheckSatisfied(prob.q0, 1e-6) for _, e in prob.once)):
        return _hold_still(prob, n)
    trajopt = KinematicTrajectoryOptimization(nq, n, 4)
    prog = trajopt.get_mutable_prog()
    trajopt.AddDurationCost(o.duration_weight)
    trajopt.AddPathLengthCost(o.path_length_weight)
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    trajopt.AddPositionBounds(lo, hi)
    vmax = np.minimum(plant.GetVelocityUpperLimits(), 1e3) * o.velocity_fraction
    trajopt.AddVelocityBounds(-vmax, vmax)
    amax = np.full(nq, o.arm_acceleration)
    amax[[bm.ix, bm.iy, bm.iyaw]] = o.base_acceleration
    trajopt.AddAccelerationBounds(-amax, amax)
    if fixed_duration is not None:
        trajopt.AddDurationConstraint(fixed_duration, fixed_duration)
    else:
        trajopt.AddDurationConstraint(o.min_duration_s, o.max_duration_s)
    trajopt.AddPathPositionConstraint(prob.q0, prob.q0, 0)
    if v_start is None or np.linalg.norm(v_start) < 1e-3:
        trajopt.AddPathVelocityConstraint(np.zeros(nq), np.zeros(nq), 0)
    else:
        # A replan starts at the measured velocity (in time, not path, units): no velocity step.
        A = np.hstack([np.zeros((nq, nq)), np.eye(nq)])
        trajopt.AddVelocityConstraintAtNormalizedTime(
            LinearEqualityConstraint(A, np.clip(np.asarray(v_start, float), -vmax, vmax)), 0)
    trajopt.AddPathVelocityConstraint(np.zeros(nq), np.zeros(nq), 1)
    if pin_end_m is not None:
        lb, ub = np.full(nq, -np.inf), np.full(nq, np.inf)
        lb[[bm.ix, bm.iy]] = q_goal[[bm.ix, bm.iy]] - pin_end_m
        ub[[bm.ix, bm.iy]] = q_goal[[bm.ix, bm.iy]] + pin_end_m
        trajopt.AddPathPositionConstraint(lb, ub, 1)
    cp, dur = trajopt.control_points(), trajopt.duration()
    xvars = np.concatenate([cp[bm.ix, :], cp[bm.iy, :], [dur]])
    basis = trajopt.basis()

    def exact(c, s, offset_s, kind=None):
        """A base relation to a moving object, exact in time; None when c has no such form."""
        if c.child not in prob.moving_fp or c.parent != "base":
            return None
        m = o.margins
        a = c.expression == "active"
        if c.relation == "proximity":
            r = prob.radii[c]
            lb, ub, kind = (0.0, r * r, "sqdist") if a else (r * r, np.inf, "sqdist")
        elif c.relation in ("half_plane_x", "half_plane_y"):
            kind = "x" if c.relation == "half_plane_x" else "y"
            lb, ub = (m.half_plane_m, np.inf) if a else (-np.inf, -m.half_plane_m)
        else:
            return None
        B = np.array([basis.EvaluateBasisFunctionI(i, s) for i in range(n)])
        return rel.moving_base_relation(kind, bm, prob.moving_fp[c.child], B, s, offset_s, lb, ub, rel.label(c))

    for c, e in prob.terminal + prob.contact_constraints(attempt):
        ex = exact(c, 1.0, o.settle_s)
        if ex is not None:
            prog.AddConstraint(ex, xvars)
        else:
            trajopt.AddPathPositionConstraint(e, 1)
    # The base stays in the workspace all along (linear in q, so on the control points).
    for k in range(n):
        prog.AddConstraint(prob.workspace, cp[:, k])
    s_path = np.linspace(0, 1, o.path_samples)[1:]
    for c, e in prob.path:
        for s in s_path:
            ex = exact(c, s, 0.0)
            if ex is not None:
                prog.AddConstraint(ex, xvars)
            else:
                trajopt.AddPathPositionConstraint(e, s)

    def clearance(s, offset_s):
        r = prob.robot_radius + o.margins.moving_clearance_m
        B = np.array([basis.EvaluateBasisFunctionI(i, s) for i in range(n)])
        for name, mf in prob.moving_fp.items():
            if name in prob.touched:
                continue
            prog.AddConstraint(rel.moving_base_relation("sqdist", bm, mf, B, s, offset_s, r * r, np.inf,
                                                        f"base clear of moving {name} at s={s:.2f}"), xvars)

    # Initial guess: straight line to the IK goal, duration from the base distance.
    detour = guess_points is not None
    if prob.once:  # SPEC 9.3: the once relations hold at a waypoint at s_once (rel.once_waypoint)
        s_once, through = _once_guess(prob, q_goal, n)
        for _, e in prob.once:
            trajopt.AddPathPositionConstraint(e, s_once)
        if guess_points is None:
            guess_points = through
    if guess_points is None:
        guess_points = np.linspace(prob.q0, q_goal, n)
    d_base = float(np.sum(np.linalg.norm(np.diff(guess_points[:, [bm.ix, bm.iy]], axis=0), axis=1)))
    d_yaw = abs(q_goal[bm.iyaw] - prob.q0[bm.iyaw])
    T0 = fixed_duration or max(1.0, 1.3 * d_base / (0.9 * o.velocity_fraction) + d_yaw / 1.2 + 0.5)
    guess = BsplineTrajectory(trajopt.basis(), np.asarray(guess_points).T)
    trajopt.SetInitialGuess(guess)
    prog.SetInitialGuess(trajopt.duration(), T0)
    budget = budget or _Budget(o)

    def add_collisions(T_est):
        s_col = np.linspace(0, 1, o.collision_samples)[1:]
        for s in s_col[:-1]:
            trajopt.AddPathPositionConstraint(prob.collision_static, s)
        trajopt.AddPathPositionConstraint(prob.collision_all, 1)
        if prob.moving_fp:
            for s in s_col:
                clearance(s, 0.0)
            for off in np.linspace(0.0, o.settle_s, 4)[1:]:
                clearance(1.0, off)

    _t = time.perf_counter()
    if o.two_stage and not detour:  # a stage without collisions would straighten a detour back
        result = budget.solve(prog, None, o)
        _debug(f"stage 1: {result.get_solution_result()} {time.perf_counter() - _t:.3f} s")
        ok, names = _feasible(prog, result)
        if ok:
            prog.SetInitialGuess(prog.decision_variables(), result.GetSolution(prog.decision_variables()))
    T_est = prob.T_pred if prob.moving else T0
    add_collisions(T_est if prob.moving else T0)
    _t = time.perf_counter()
    result = budget.solve(prog, prog.GetInitialGuess(prog.decision_variables()), o)
    _debug(f"stage 2: {result.get_solution_result()} {time.perf_counter() - _t:.3f} s")
    for refinement in range(o.refinements + 1):
        # Nearly feasible is enough here: the dense check with SPEC thresholds decides.
        ok, names = _feasible(prog, result, tol=o.accept_tol)
        if not ok:
            _debug(f"trajectory ({'detour' if detour else 'straight'} seed, refinement {refinement}): "
                   f"{result.get_solution_result()} {names[:3]}")
            return ("trajectory", names)
        traj = trajopt.ReconstructTrajectory(result)
        T = traj.end_time() - traj.start_time()
        failing: dict = {}
        check = dense_check(prob, traj, failing=failing)
        bad = [k for k, v in check.items() if not v[1]]
        if not bad:
            break
        _debug(f"dense check ({'detour' if detour else 'straight'} seed, refinement {refinement}): "
               f"{[(k, round(check[k][0], 4)) for k in bad]}")
        # Constrain the path where the dense check found it broken (between the sampled s), re-solve warm.
        relevance.widen(prob, [c.child for c in failing if c.relation == "contact"])  # a far object was hit
        added = 0
        for c, s_list in failing.items():
            for s in s_list:
                if c.relation == "contact" and c.parent == "robot" and c.child not in prob.moving:
                    trajopt.AddPathPositionConstraint(prob.collision_static, float(s))
                    added += 1
                elif c.window == "path":
                    for _, e in prob.path:
                        trajopt.AddPathPositionConstraint(e, float(s))
                        added += 1
        if not added or refinement == o.refinements:
            return ("dense check", bad)
        prog.SetInitialGuess(prog.decision_variables(), result.GetSolution(prog.decision_variables()))
        result = budget.solve(prog, prog.GetInitialGuess(prog.decision_variables()), o)
    ts = np.linspace(traj.start_time(), traj.end_time(), max(int(math.ceil(T * 50)), 2) + 1)
    qs = np.array([np.asarray(traj.value(t)).ravel() for t in ts])
    return PlanResult(True, "ok", traj, ts - ts[0], qs, prob.joint_names, float(T), 0.0,
                      check={k: v[0] for k, v in check.items()})


def _once_guess(prob: _Problem, q_goal: np.ndarray, n: int) -> tuple[float, np.ndarray]:
    """Where on the motion the once relations hold (path time s) and control points through that
    waypoint (the base's, `rel.once_waypoint`; the arm interpolated)."""
    start, goal = prob.bm.xy(prob.q0), prob.bm.xy(q_goal)
    others = [c for c in prob.constraints if c.window == "path"]
    way = rel.once_waypoint(prob.tworld, [c for c, _ in prob.once], others, start, goal)
    if way is None:
        return 0.5, np.linspace(prob.q0, q_goal, n)
    d1, d2 = float(np.linalg.norm(way - start)), float(np.linalg.norm(goal - way))
    s_once = float(np.clip(d1 / max(d1 + d2, 1e-9), 0.2, 0.8))
    q_way = prob.bm.q_for(way[0], way[1], 0.0, 0.5 * (prob.q0 + q_goal))
    q_way[prob.bm.iyaw] = 0.5 * (prob.q0[prob.bm.iyaw] + q_goal[prob.bm.iyaw])
    u = np.linspace(0.0, 1.0, n)
    pts = np.array([prob.q0 + (q_way - prob.q0) * (x / s_once) if x <= s_once
                    else q_way + (q_goal - q_way) * ((x - s_once) / (1.0 - s_once)) for x in u])
    return s_once, pts


def _with_end_state(prob: _Problem, result: PlanResult) -> PlanResult:
    """Record where the base and the gripper are at the end (the next stage starts there)."""
    q = np.asarray(result.trajectory.value(result.trajectory.end_time())).ravel()
    result.end_pose = prob.bm.pose(q)
    result.end_gripper = tuple(float(x) for x in prob.gp.eval(q)[0])
    return result


def _holds_at_start(prob: _Problem, v_start, v_tol: float = 0.05) -> bool:
    """Whether the robot, (nearly) at rest, already satisfies every encoded relation with the
    planning margins, collisions and the workspace included: then it stays where it is (a
    replan from a satisfied state must not start a new motion)."""
    if v_start is not None and np.abs(np.asarray(v_start, float)).max() > v_tol:
        return False
    q = prob.q0
    evaluators = [e for _, e in prob.terminal + prob.path + prob.once + prob.contact_constraints(0)]
    evaluators += [prob.collision_all, prob.workspace]
    return all(e.CheckSatisfied(q, 1e-6) for e in evaluators)


def _hold_still(prob: _Problem, n: int):
    """The set already holds at the start: a motion that stays put for the minimum duration."""
    T = prob.options.min_duration_s
    basis = BsplineBasis(4, n, KnotVectorType.kClampedUniform, 0.0, T)
    traj = BsplineTrajectory(basis, [prob.q0.reshape(-1, 1)] * n)
    check = dense_check(prob, traj)
    bad = [k for k, v in check.items() if not v[1]]
    if bad:
        return ("dense check", bad)
    ts = np.linspace(0.0, T, 26)
    return PlanResult(True, "ok (the set holds at the start)", traj, ts, np.tile(prob.q0, (len(ts), 1)),
                      prob.joint_names, T, 0.0, check={k: v[0] for k, v in check.items()}, holds_at_start=True)


# The refinement constrains samples a little inside SPEC as well (a near miss now is a miss in simulation).
_REFINE_MARGIN = {"contact": 0.01, "proximity": 0.02}


def _grid_seed(prob: _Problem, q_goal: np.ndarray) -> np.ndarray | None:
    """Control points along a shortest grid path for the base (Dijkstra, 8-connected), around
    object footprints grown by the base's half diagonal and out of path-window regions;
    None when the grid finds no path or the straight line is already clear."""
    import heapq

    from drake_dcg import geometry

    o, bm, w = prob.options, prob.bm, prob.world
    x0, x1, y0, y1 = w.workspace
    h = o.grid_step_m
    xs, ys = np.arange(x0, x1 + 1e-9, h), np.arange(y0, y1 + 1e-9, h)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    P = np.stack([X.ravel(), Y.ravel()], axis=-1)
    free = np.ones(len(P), dtype=bool)
    grow = prob.robot_radius + o.margins.collision_m
    free &= ~spatial.points_near_footprints(P, [o for o in w.objects if o.name not in prob.moving], grow)
    for c in prob.constraints:
        if c.window == "path" and c.parent == "base" and c.relation == "proximity" and c.child not in prob.moving:
            d = geometry.rect_distance(P, w.object(c.child).pose, w.object(c.child).size)
            r = prob.radii[c]
            free &= (d >= r) if c.expression == "inverted" else (d <= r)
    free = free.reshape(X.shape)
    start, goal = bm.xy(prob.q0), bm.xy(q_goal)

    def cell(p):
        return (int(np.clip(round((p[0] - x0) / h), 0, len(xs) - 1)), int(np.clip(round((p[1] - y0) / h), 0, len(ys) - 1)))

    s_cell, g_cell = cell(start), cell(goal)
    # Start and goal are feasible by construction; open their cells and neighbours.
    for ci, cj in (s_cell, g_cell):
        free[max(ci - 2, 0):ci + 3, max(cj - 2, 0):cj + 3] = True
    dist = {s_cell: 0.0}
    parent = {}
    heap = [(0.0, s_cell)]
    steps = [(1, 0, 1.0), (-1, 0, 1.0), (0, 1, 1.0), (0, -1, 1.0),
             (1, 1, 1.414), (1, -1, 1.414), (-1, 1, 1.414), (-1, -1, 1.414)]
    found = False
    while heap:
        d, (i, j) = heapq.heappop(heap)
        if (i, j) == g_cell:
            found = True
            break
        if d > dist.get((i, j), np.inf):
            continue
        for di, dj, cost in steps:
            ni, nj = i + di, j + dj
            if 0 <= ni < free.shape[0] and 0 <= nj < free.shape[1] and free[ni, nj]:
                nd = d + cost
                if nd < dist.get((ni, nj), np.inf):
                    dist[(ni, nj)] = nd
                    parent[(ni, nj)] = (i, j)
                    heapq.heappush(heap, (nd, (ni, nj)))
    if not found:
        return None
    path = [g_cell]
    while path[-1] != s_cell:
        path.append(parent[path[-1]])
    pts = np.array([[xs[i], ys[j]] for i, j in reversed(path)])
    pts[0], pts[-1] = start, goal
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    if arc[-1] <= np.linalg.norm(goal - start) * 1.05:
        return None  # no detour: the straight line was as good
    n = o.num_control_points
    u = np.linspace(0, arc[-1], n)
    base = np.stack([np.interp(u, arc, pts[:, 0]), np.interp(u, arc, pts[:, 1])], axis=-1)
    out = np.linspace(prob.q0, q_goal, n)
    qxy = np.linalg.solve(bm.A, (base - bm.p0).T).T
    out[:, bm.ix], out[:, bm.iy] = qxy[:, 0], qxy[:, 1]
    return out


def dense_check(prob: _Problem, traj, n: int | None = None, end_time: float | None = None,
                failing: dict | None = None) -> dict[str, tuple[float, bool]]:
    """Worst SPEC margin of every constraint over n samples of the motion (objects as predicted).

    `end_time` (moving objects): judge the terminal sample as if the motion ended then (a plan
    solved for that prediction time, before its duration has settled).
    """
    o = prob.options
    n = n or o.dense_samples
    plant = prob.plant
    t0, t1 = traj.start_time(), traj.end_time()
    ts = np.linspace(t0, t1, n)
    qs = [np.asarray(traj.value(t)).ravel() for t in ts]
    # Terminal state as judged: at rest at the end, objects `settle_s` later.
    ctx = prob.pc_scratch
    gframe = plant.GetFrameByName("gripper", prob.pp.robot_instance)
    out: dict[str, tuple[float, bool]] = {}
    checks = relevance.CollisionChecks(prob.constraints, prob.moving)  # far objects cost nothing per sample
    worst: dict[Constraint, float] = checks.initial()
    static_names = [nm for nm in prob.gi.objects if nm not in prob.moving]
    qo_port = plant.get_geometry_query_input_port()
    for k, (t, q) in enumerate(zip(ts, qs)):
        last = k == n - 1
        time_s = (t - t0) + (o.settle_s if last else 0.0)
        if last and end_time is not None:
            time_s = end_time + o.settle_s
        world_t = prediction.predict_world(prob.world, time_s) if prob.moving else prob.world
        base = prob.bm.pose(q)
        plant.SetPositions(ctx, q)
        gripper = plant.CalcPointsPositions(ctx, gframe, np.zeros(3), plant.world_frame()).ravel()
        dists = _signed_distances(prob, q, static_names, world_t, base)
        for c in checks.at(dists):
            if c.window == "terminal" and not last:
                continue
            obj = world_t.object(c.child)
            rd = gd = None
            if c.relation == "contact":
                if dists is None:
                    dists = _signed_distances(prob, q, static_names, world_t, base)
                rd, gd = dists.get(c.child, (None, None))
            m = rel.spec_margin(c, base=base, gripper=gripper, obj=obj, robot_distance=rd, gripper_distance=gd,
                                obj2=world_t.object(c.child2) if c.child2 else None, start_xy=prob.world.start_xy)
            if c.window == "once":  # SPEC 9.3: its best sample counts
                worst[c] = max(worst.get(c, -np.inf), m)
                continue
            worst[c] = min(worst.get(c, np.inf), m)
            if failing is not None and not last and not rel.holds(c, m - _REFINE_MARGIN.get(c.relation, 0.0)):
                failing.setdefault(c, []).append((t - t0) / max(t1 - t0, 1e-9))
    for c, m in worst.items():
        out[c.describe()] = (float(m), rel.holds(c, m))
    return out


def _signed_distances(prob: _Problem, q, static_names, world_t, base) -> dict:
    """(robot, gripper) minimum signed distance to each object at q (capped; relevance.py:
    broadphase over every object); moving objects by footprint."""
    plant = prob.plant
    ctx = prob.pc_check
    plant.SetPositions(ctx, q)
    qo = plant.get_geometry_query_input_port().Eval(ctx)
    out = relevance.robot_object_distances(qo, prob.gi, static_names)
    out.update(prob.outside.distances(base[:2]))  # objects left out of the plant: lower bounds
    for name in prob.moving:
        o = world_t.object(name)
        d = o.footprint_distance(base[:2]) - prob.robot_radius
        out[name] = (d, d)
    return out


def scaled_speed(options: PlannerOptions, speed: float) -> PlannerOptions:
    """SPEC 9.4 manner ("slowly": speed 0.5): the base and arm velocity and acceleration limits
    the planner uses, scaled; the simulation follows the planned trajectory, so its motion is too."""
    if speed == 1.0:
        return options
    if not 0.0 < speed <= 1.0:
        raise ValueError(f"speed {speed:g}: a factor in (0, 1] expected")
    from dataclasses import replace

    return replace(options, velocity_fraction=options.velocity_fraction * speed,
                   base_acceleration=options.base_acceleration * speed,
                   arm_acceleration=options.arm_acceleration * speed)
