"""Execute a plan in the simulated scene, record it, and judge it against its set.

`simulate` tracks the plan's trajectory with the robot's joint PD controllers
(TrajectorySource with its derivative into the desired-state port; gravity
compensation comes from the scene build) while free objects glide and collide.
`judge` applies SPEC section 4 to a `Recording`: terminal constraints at the
last sample against the objects' poses at that time, path constraints at every
sample, robot contact by the plant's signed distances sampled during the run.
`run_constraints` is the `run` command's whole pipeline (SPEC section 6).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Sequence

import numpy as np
from pydrake.math import RollPitchYaw

from drake_dcg.jsonio import atomic_write_text
from drake_dcg.regions import draw_stage_goal_regions, show_current_stage
from drake_dcg.planning import prediction, relevance
from drake_dcg.planning import relations as rel
from drake_dcg.planning.alternatives import AlternativesPlan, plan_alternatives
from drake_dcg.planning.planner import PlannerOptions, PlanResult, plan, scaled_speed
from drake_dcg.scene.schema import ROBOT_FOOTPRINTS, Scene
from drake_dcg.symbols import Constraint, stages_of
from drake_dcg.world import WorldModel

EXIT_OK, EXIT_NO_PLAN, EXIT_UNSATISFIED = 0, 3, 4
# Signed distances beyond this are recorded as this value (the judge's thresholds are far below).
DISTANCE_CAP_M = 1.0


@dataclass
class Recording:
    """A motion sampled over time: base [x, y, yaw], gripper [x, y, z], objects {name: [x, y, yaw]}.

    robot_distance / gripper_distance: per object, the minimum signed distance
    between any robot (gripper) collision geometry and the object's geometry at
    each sample (capped at DISTANCE_CAP_M).
    """

    t: np.ndarray
    base: np.ndarray
    gripper: np.ndarray
    objects: dict[str, np.ndarray]
    robot_distance: dict[str, np.ndarray] = field(default_factory=dict)
    gripper_distance: dict[str, np.ndarray] = field(default_factory=dict)
    joint_names: list[str] | None = None
    q: np.ndarray | None = None
    real_time_s: float = 0.0
    cpu_time_s: float = 0.0                # this process's CPU time over the same loop (a loaded machine's wall
                                           # clock counts other processes' turns too)
    stage_ends: list[float] | None = None  # SPEC 8.2: t_1 .. t_K (t_K the last sample); None for one stage
    replans: int = 0                       # plans made after the first while the motion ran
    # SPEC 9.8: every object's box centre and orientation [x, y, z, roll, pitch, yaw] per sample
    # (world frame), the fingers' opening [m] per sample, and how a held object was held.
    objects_3d: dict[str, np.ndarray] = field(default_factory=dict)
    fingers: np.ndarray | None = None
    grasp: str | None = None
    phases: list | None = None             # manipulation phases (planning.manipulation.Phase)
    notes: list = field(default_factory=list)  # what the simulated run did beyond the plan (a grasp retried)

    @property
    def motion_s(self) -> float:
        """How long the robot actually moved: until its last sample faster than 1 cm/s or 0.01 rad/s."""
        if len(self.t) < 2:
            return 0.0
        d = np.abs(np.diff(self.base, axis=0)) / np.maximum(np.diff(self.t), 1e-9)[:, None]
        moving = np.nonzero((d[:, :2].max(axis=1) > 0.01) | (d[:, 2] > 0.01))[0]
        return float(self.t[moving[-1] + 1] - self.t[0]) if len(moving) else 0.0

    @property
    def path_length_m(self) -> float:
        """Distance the base origin travelled."""
        return float(np.sum(np.linalg.norm(np.diff(self.base[:, :2], axis=0), axis=1))) if len(self.t) > 1 else 0.0

    def __len__(self) -> int:
        return len(self.t)

    def to_json(self, hz: float | None = None) -> dict:
        """SPEC section 6 `trajectory`; subsampled to about `hz` (>= 20), always keeping the last sample."""
        idx = np.arange(len(self.t))
        if hz is not None and len(self.t) > 1:
            dt = float(np.median(np.diff(self.t)))
            step = max(int(round(1.0 / (hz * dt))), 1) if dt > 0 else 1
            idx = idx[::step]
            if idx[-1] != len(self.t) - 1:
                idx = np.append(idx, len(self.t) - 1)
        r = lambda a: [[round(float(v), 5) for v in row] for row in np.asarray(a)[idx]]  # noqa: E731
        out = {"t": [round(float(self.t[i]), 5) for i in idx], "base": r(self.base), "gripper": r(self.gripper),
               "objects": {n: r(p) for n, p in self.objects.items()}}
        if self.q is not None and self.joint_names is not None:
            out["joint_names"] = list(self.joint_names)
            out["q"] = r(self.q)
        if self.stage_ends:
            out["stage_ends"] = [round(float(t), 5) for t in self.stage_ends[:-1]] + [out["t"][-1]]
        if self.objects_3d:
            out["objects_3d"] = {n: r(p) for n, p in self.objects_3d.items()}
        if self.fingers is not None:
            out["fingers"] = [round(float(v), 5) for v in np.asarray(self.fingers)[idx]]
        if self.phases:
            out["phases"] = [p.to_json() for p in self.phases]
        return out


@dataclass(frozen=True)
class ConstraintVerdict:
    constraint: Constraint
    holds: bool
    margin: float   # worst SPEC margin (>= 0 holds; half-planes need > 0)
    at_s: float     # time of the worst sample

    def to_json(self) -> dict:
        return dict(self.constraint.to_dict(), holds=self.holds, margin=round(self.margin, 4), at_s=round(self.at_s, 3))


@dataclass(frozen=True)
class Judgement:
    satisfied: bool
    verdicts: tuple[ConstraintVerdict, ...]
    # SPEC 9.8 rules outside the set (objects the set does not move shift at most 0.02 m):
    # (description, holds, margin); and for failed manipulation constraints, why in words.
    checks: tuple[tuple[str, bool, float], ...] = ()
    reasons: tuple[tuple[Constraint, str], ...] = ()

    @property
    def violations(self) -> list[str]:
        why = dict(self.reasons)
        out = [f"{v.constraint.describe()} (margin {v.margin:+.3f} at t={v.at_s:.2f} s"
               + (f": {why[v.constraint]}" if v.constraint in why else "") + ")"
               for v in self.verdicts if not v.holds]
        return out + [f"{d} (margin {m:+.3f})" for d, ok, m in self.checks if not ok]

    def to_json(self) -> dict:
        out = {"satisfied": self.satisfied, "constraints": [v.to_json() for v in self.verdicts]}
        if self.checks:
            out["checks"] = [{"check": d, "holds": ok, "margin": round(m, 4)} for d, ok, m in self.checks]
        return out


def stage_samples(recording: Recording, constraints: Sequence[Constraint],
                  stage_ends: Sequence[float] | None = None) -> dict[int | None, tuple[int, list[int]]]:
    """Per stage (SPEC 8.2): the sample its terminal constraints are judged at (nearest t_k) and
    the samples its path constraints are judged over ([t_(k-1), t_k]); key None: stage-less
    constraints (the last sample, every sample)."""
    n = len(recording)
    out: dict[int | None, tuple[int, list[int]]] = {None: (n - 1, list(range(n)))}
    K = stages_of(constraints)
    if K < 2:
        out[1] = out[None]
        return out
    ends = list(stage_ends if stage_ends is not None else (recording.stage_ends or []))
    if len(ends) != K:
        raise ValueError(f"judge: a {K}-stage set needs {K} stage ends, got {len(ends)}")
    ends[-1] = float(recording.t[-1])
    t = np.asarray(recording.t)
    begin = 0.0
    for k, end in enumerate(ends, 1):
        at = int(np.argmin(np.abs(t - end)))
        span = [i for i in range(n) if begin - 1e-9 <= t[i] <= end + 1e-9] or [at]
        out[k] = (at, span)
        begin = end
    return out


def judge(recording: Recording, constraints: Sequence[Constraint], scene: Scene,
          stage_ends: Sequence[float] | None = None) -> Judgement:
    """SPEC section 4 semantics on a recording: terminal constraints at the last sample, path
    constraints at every sample; a staged set's (SPEC 8.2) terminal constraints of stage k at the
    sample nearest t_k, its path constraints over [t_(k-1), t_k], each against the objects'
    poses at that sample (`stage_ends`, default `recording.stage_ends`)."""
    from drake_dcg import manipulation_judge as mj
    from drake_dcg.symbols import UNMOVED_SHIFT_M, moved_objects

    world = WorldModel.from_scene(scene)
    samples = stage_samples(recording, list(constraints), stage_ends)
    verdicts, reasons = [], []
    manip = [c for c in constraints if mj.is_manipulation(c)]
    mjudge = mj.ManipulationJudge(recording, scene) if manip and recording.objects_3d else None
    for c in dict.fromkeys(constraints):
        at, span = samples[c.stage if c.stage in samples else None]
        if mj.is_manipulation(c):
            if mjudge is None:
                verdicts.append(ConstraintVerdict(c, False, math.nan, 0.0))
                reasons.append((c, "the recording has no 3-D object poses to judge it"))
                continue
            worst, t_worst, why = math.inf, 0.0, ""
            for k in ([at] if c.window == "terminal" else span):
                m, w = mjudge.margin(c, k)
                if math.isnan(m) or m < worst:
                    worst, t_worst, why = m, float(recording.t[k]), w
                    if math.isnan(m):
                        break
            holds = bool(worst >= 0.0)
            verdicts.append(ConstraintVerdict(c, holds, float(worst), t_worst))
            if not holds:
                reasons.append((c, why))
            continue
        if c.is_implicit_collision and len(span) == len(recording):  # every sample: vectorised (relevance.py)
            worst, t_worst = relevance.worst_collision_margin(recording, c)
            verdicts.append(ConstraintVerdict(c, rel.holds(c, worst), worst, t_worst))
            continue
        obj0 = world.object(c.child)
        idx = [at] if c.window == "terminal" else span
        once = c.window == "once"  # SPEC 9.3: holds when its best sample of the stage does
        worst, at = (-math.inf if once else math.inf), 0.0
        for k in idx:
            obj = _recorded(recording, obj0, k)
            obj2 = _recorded(recording, world.object(c.child2), k) if c.child2 else None
            rd = _get(recording.robot_distance, c.child, k)
            gd = _get(recording.gripper_distance, c.child, k)
            m = rel.spec_margin(c, base=recording.base[k], gripper=recording.gripper[k], obj=obj,
                                robot_distance=rd, gripper_distance=gd, obj2=obj2, start_xy=world.start_xy)
            if math.isnan(m):
                worst, at = m, float(recording.t[k])
                break
            if (m > worst) if once else (m < worst):
                worst, at = m, float(recording.t[k])
        verdicts.append(ConstraintVerdict(c, rel.holds(c, worst), float(worst), at))
    checks = []
    if mjudge is not None:
        for name, shift in sorted(mjudge.unmoved_shifts(moved_objects(constraints)).items()):
            ok = shift <= UNMOVED_SHIFT_M
            if not ok or shift > 0.005:
                checks.append((f"{name} (not moved by the set) shifted {shift:.3f} m", ok, UNMOVED_SHIFT_M - shift))
    return Judgement(all(v.holds for v in verdicts) and all(ok for _, ok, _ in checks), tuple(verdicts),
                     tuple(checks), tuple(reasons))


def _get(d: dict, name: str, k: int):
    a = d.get(name)
    return None if a is None else float(a[k])


def _recorded(recording: Recording, obj, k: int):
    """The object at sample k as recorded; a landmark with no recorded poses (SPEC 9.2's start) as is."""
    poses = recording.objects.get(obj.name)
    return obj if poses is None else _object_at(obj, tuple(poses[k]))


def _object_at(obj, pose):
    """The scene object at a recorded pose (semantics from the scene, pose from the recording)."""
    return replace(obj, pose=tuple(float(v) for v in pose))


# -- simulation --------------------------------------------------------------------------

class _Probe:
    """Reads base, gripper, objects, q and signed distances from the simulation plant."""

    def __init__(self, plant, robot_instance, object_instances: dict, fixed: dict | None = None,
                 scene: Scene | None = None):
        self.plant = plant
        self.robot = robot_instance
        self.base_frame = plant.GetFrameByName("base", robot_instance)
        self.gripper_frame = plant.GetFrameByName("gripper", robot_instance)
        self.bodies = {n: plant.GetBodyByName(n, mi) for n, mi in object_instances.items()}
        gi = rel.GeometryIndex.from_plant(plant, robot_instance, object_instances)
        self.gi = gi
        self.gripper = set(gi.gripper)
        # Objects that cannot move here (welded, or left out of the plant as out of reach): their pose once.
        self.fixed = {n: list(p) for n, p in (fixed or {}).items()}
        self.bodies = {n: b for n, b in self.bodies.items() if n not in self.fixed}
        self.distances = relevance.CandidateDistances(gi, cap=DISTANCE_CAP_M, fixed_xy=self.fixed)
        self.joint_names = []
        self.q_index = []
        for ji in plant.GetJointIndices(robot_instance):
            j = plant.get_joint(ji)
            if j.num_positions() == 1:
                self.joint_names.append(j.name())
                self.q_index.append(j.position_start())
        self.finger_index = [self.q_index[self.joint_names.index(f)] for f in ("finger_left_joint", "finger_right_joint")
                             if f in self.joint_names]
        # Box centres above the body origins (footprint centre at the bottom); fixed objects' 3-D poses.
        self.half_height = {}
        self.fixed_3d = {}
        if scene is not None:
            for o in scene.objects:
                self.half_height[o.name] = float(o.size[2]) / 2
                if o.name in self.fixed:
                    x, y, yaw = (float(v) for v in self.fixed[o.name])
                    self.fixed_3d[o.name] = [x, y, float(getattr(o, "z", 0.0)) + float(o.size[2]) / 2, 0.0, 0.0, yaw]

    def sample(self, plant_context):
        plant = self.plant
        X = self.base_frame.CalcPoseInWorld(plant_context)
        R = X.rotation().matrix()
        base = [*X.translation()[:2], math.atan2(R[1, 0], R[0, 0])]
        g = self.gripper_frame.CalcPoseInWorld(plant_context).translation()
        objs, objs3 = {}, {}
        for n, b in self.bodies.items():
            Xo = plant.EvalBodyPoseInWorld(plant_context, b)
            Ro = Xo.rotation().matrix()
            objs[n] = [Xo.translation()[0], Xo.translation()[1], math.atan2(Ro[1, 0], Ro[0, 0])]
            c = Xo.multiply(np.array([0.0, 0.0, self.half_height.get(n, 0.0)]))
            rpy = RollPitchYaw(Xo.rotation()).vector()
            objs3[n] = [*c, *rpy]
        for n, p3 in self.fixed_3d.items():
            objs3[n] = list(p3)
        positions = plant.GetPositions(plant_context)
        q = positions[self.q_index]
        fingers = float(sum(positions[i] for i in self.finger_index)) if self.finger_index else 0.0
        qo = plant.get_geometry_query_input_port().Eval(plant_context)
        for n, pose in self.fixed.items():
            objs[n] = list(pose)
        rd, gd = self.distances.measure(qo, objs)  # exact for the objects within reach (relevance.py)
        for n in self.fixed:  # not in the plant: beyond the cap by construction
            if n not in rd:
                rd[n] = gd[n] = DISTANCE_CAP_M
        return base, list(g), objs, q, rd, gd, objs3, fingers


def _assemble(samples, probe: _Probe, real_time_s: float) -> Recording:
    ts, bases, grips, objs, qs, rds, gds, objs3, fingers = zip(*samples)
    names = list(objs[0].keys())
    names3 = list(objs3[0].keys())
    return Recording(
        t=np.array(ts), base=np.array(bases), gripper=np.array(grips),
        objects={n: np.array([o[n] for o in objs]) for n in names},
        robot_distance={n: np.array([r[n] for r in rds]) for n in names},
        gripper_distance={n: np.array([g[n] for g in gds]) for n in names},
        joint_names=list(probe.joint_names), q=np.array(qs), real_time_s=real_time_s,
        objects_3d={n: np.array([o[n] for o in objs3]) for n in names3},
        fingers=np.array(fingers) if probe.finger_index else None)


def _plan_to_port(builder, parts, plan_result: PlanResult):
    """TrajectorySource(q, qdot) of the plan, permuted into the desired-state port's actuator order."""
    from pydrake.systems.primitives import MatrixGain, TrajectorySource

    from drake_dcg.scene.build import actuated_joint_names

    order = actuated_joint_names(parts.plant, parts.robot_instance)
    names = list(plan_result.joint_names)
    nq = len(names)
    P = np.zeros((2 * len(order), 2 * nq))
    for i, jn in enumerate(order):
        k = names.index(jn)
        P[i, k] = 1.0
        P[len(order) + i, nq + k] = 1.0
    source = builder.AddSystem(TrajectorySource(plan_result.trajectory, output_derivative_order=1))
    source.set_name("plan_trajectory")
    gain = builder.AddSystem(MatrixGain(P))
    gain.set_name("plan_to_actuator_order")
    builder.Connect(source.get_output_port(), gain.get_input_port())
    builder.Connect(gain.get_output_port(), parts.desired_state_input_port)
    return source


def simulate(scene: Scene, plan_result: PlanResult | None, *, settle_s: float = 0.5, record_hz: float = 20.0,
             replan_period: float | None = None, meshcat=None, constraints: Sequence[Constraint] | None = None,
             check_hz: float = 50.0, duration_s: float | None = None,
             options: PlannerOptions | None = None, stage_region_paths: Sequence[str] = (),
             weld_grasps: dict | None = None, anchored: Sequence[str] = (), watch=None) -> Recording:
    """Simulate the scene while the robot tracks `plan_result` (or replans every `replan_period` s).

    Samples at max(record_hz, check_hz) from t = 0 to the motion's end plus
    `settle_s`; Recording.to_json(record_hz) gives the SPEC trajectory.
    With `replan_period`, a `ConstraintPlanner` (systems.py) replans from the
    measured state for `constraints` (default: the set the plan was made for).
    `watch(parts)` makes a callable `(t, plant_context, source)`, called after every sample, that
    may swap the tracked trajectory (`source.UpdateTrajectory`) and return the motion's new end
    time (grasp_retry.SlipWatch: a slipped grasp retried).
    """
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    from drake_dcg.scene.build import add_scene_to_builder, set_initial_state

    builder = DiagramBuilder()
    # Large scenes: simulate without the static objects this motion cannot reach (relevance.py; not when
    # replanning may change the motion, nor when drawing).
    far = () if replan_period or meshcat is not None else relevance.anchored_for_simulation(scene, plan_result)
    welds = _grasp_welds(plan_result) if weld_grasps else {}
    parts = add_scene_to_builder(builder, scene, unreachable=far, grasp_welds=welds,
                                 anchored=[n for n in anchored if n not in far])
    planner = None
    if replan_period:
        from drake_dcg.systems import ConstraintPlanner, constant_constraints

        if constraints is None and plan_result is not None:
            constraints = plan_result.constraints
        if not constraints:
            raise ValueError("simulate: replan_period needs the constraints to replan")
        planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=scene,
                                                 replan_period=replan_period, initial_plan=plan_result,
                                                 options=options, follow_moving=False)
        builder.Connect(constant_constraints(builder, constraints).get_output_port(), planner.constraints_input)
    else:
        if plan_result is None or plan_result.trajectory is None:
            raise ValueError("simulate: no trajectory to track (the plan failed)")
        source = _plan_to_port(builder, parts, plan_result)
    watcher = watch(parts) if watch is not None and planner is None else None
    visualizer = None
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer

        visualizer = MeshcatVisualizer.AddToBuilder(builder, parts.scene_graph, meshcat)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    set_initial_state(parts, context)
    plant_context = parts.plant.GetMyMutableContextFromRoot(context)
    probe = _Probe(parts.plant, parts.robot_instance, parts.object_instances, fixed=parts.unreachable, scene=scene)
    if duration_s is None:
        duration_s = plan_result.duration_s if plan_result is not None else 0.0
    t_end = float(duration_s) + float(settle_s)
    t_cap = 2.0 * t_end + 10.0  # replanning may stretch the motion, never without bound
    dt = 1.0 / max(record_hz, check_hz)
    if visualizer is not None:
        visualizer.StartRecording()
    simulator.Initialize()
    wall, cpu = time.perf_counter(), time.process_time()
    samples = [(0.0, *probe.sample(plant_context))]
    k = 0
    while True:
        if planner is not None:
            # The planner says when the motion is over (it may replan it longer, never past the cap).
            pctx = planner.GetMyContextFromRoot(context)
            if planner.motion_done(pctx):
                done = planner.plan_end_time(pctx)
                t_end = min((samples[-1][0] if done is None else done) + settle_s, t_cap)
            else:
                t_end = t_cap
        t_now = samples[-1][0]
        if t_now >= t_end - 1e-9:
            break
        k += 1
        t = min(k * dt, t_end)
        if t_end - t < 0.25 * dt:
            t = t_end
        if parts.weld_constraints:
            _switch_welds(parts, plant_context, welds, float(t))
        simulator.AdvanceTo(float(t))
        samples.append((float(t), *probe.sample(plant_context)))
        if watcher is not None:
            end = watcher(float(t), plant_context, source)
            if end is not None:
                t_end = float(end) + float(settle_s)
    real = time.perf_counter() - wall
    recording = _assemble(samples, probe, real)
    recording.cpu_time_s = time.process_time() - cpu
    if planner is not None:
        pctx = planner.GetMyContextFromRoot(context)
        recording.stage_ends = planner.stage_end_times(pctx, samples[-1][0])
        recording.replans = planner.status(pctx).replans
    elif plan_result is not None and plan_result.stage_ends:
        recording.stage_ends = list(plan_result.stage_ends[:-1]) + [samples[-1][0]]
    if visualizer is not None:
        if recording.stage_ends and stage_region_paths:
            show_current_stage(meshcat, stage_region_paths, recording.stage_ends)
        visualizer.StopRecording()
        visualizer.PublishRecording()
    return recording


def recording_from_plan(scene: Scene, plan_result: PlanResult, *, settle_s: float = 0.5,
                        hz: float = 50.0) -> Recording:
    """The planned motion as a Recording (SPEC `--no-sim`): objects as predicted, distances from a
    planning plant (moving objects: footprint distance minus the base's half diagonal)."""
    from drake_dcg.scene.build import build_planning_plant

    world = WorldModel.from_scene(scene)
    moving = set(prediction.moving_names(world))
    far = relevance.anchored_for_simulation(scene, plan_result)  # beyond the cap from the robot all along
    pp = build_planning_plant(scene.robot, [o for o in scene.objects if o.name not in far], robot_pose=scene.robot_pose)
    plant = pp.plant
    ctx = pp.plant_context
    probe = _Probe(plant, pp.robot_instance, pp.object_instances, fixed={o.name: o.pose for o in scene.objects},
                   scene=scene)
    radius = 0.5 * math.hypot(*ROBOT_FOOTPRINTS.get(scene.robot, (0.62, 0.62)))
    T = plan_result.duration_s
    times = np.arange(0.0, T + settle_s + 1e-9, 1.0 / hz)
    if times[-1] < T + settle_s - 1e-9:
        times = np.append(times, T + settle_s)
    samples = []
    for t in times:
        plant.SetPositions(ctx, plan_result.positions(plan_result.trajectory.start_time() + min(t, T)))
        base, g, objs, q, rd, gd, objs3, fingers = probe.sample(ctx)
        wt = prediction.predict_world(world, float(t)) if moving else world
        for n in moving:
            o = wt.object(n)
            objs[n] = list(o.pose)
            d = o.footprint_distance(base[:2]) - radius
            rd[n] = gd[n] = min(d, DISTANCE_CAP_M)
        for n in moving:
            objs3[n] = [objs[n][0], objs[n][1], objs3[n][2], 0.0, 0.0, objs[n][2]]
        samples.append((float(t), base, g, objs, q, rd, gd, objs3, fingers))
    recording = _assemble(samples, probe, 0.0)
    if plan_result.stage_ends:
        recording.stage_ends = list(plan_result.stage_ends[:-1]) + [float(times[-1])]
    return recording


# -- the run pipeline ------------------------------------------------------------------------

@dataclass
class RunOutcome:
    """SPEC section 6 `run` pieces: plan, trajectory, satisfied, and the exit code; with
    alternatives (SPEC 8.3) every alternative's outcome and the chosen one."""

    exit_code: int
    plan: PlanResult
    recording: Recording | None = None
    judgement: Judgement | None = None
    record_hz: float = 20.0
    sim_real_time_factor: float | None = None
    alternatives: AlternativesPlan | None = None
    constraints: tuple[Constraint, ...] = ()   # the set executed (the chosen alternative)
    replanned: bool = False
    notes: tuple[str, ...] = ()                # what the run did not do as asked (said, never silent)

    @property
    def chosen(self) -> int | None:
        return None if self.alternatives is None else self.alternatives.chosen

    @property
    def satisfied(self) -> bool:
        return bool(self.judgement and self.judgement.satisfied)

    @property
    def violations(self) -> list[str]:
        if self.judgement is None:
            return [self.plan.message] if not self.plan.success else []
        return self.judgement.violations

    @property
    def conflicts(self) -> list:
        return list(self.plan.conflicts)

    def summary_lines(self, simulated: bool = True) -> list[str]:
        """What happened, for the text output: each alternative's outcome, replans, motion length.
        Without a simulation (`run --no-sim`) the motion is the planned one, said as such."""
        done = "executed" if simulated else "chosen"
        lines = [f"  note: {n}" for n in self.notes]
        if self.alternatives is not None:
            for o in self.alternatives.outcomes:
                mark = f"  <- {done} (shortest)" if o.index == self.chosen else ""
                lines.append(f"  {o.describe()}{mark}")
        if self.recording is not None and self.plan.success:
            text = (f"{'executed' if simulated else 'planned, not simulated'}: {self.recording.motion_s:.2f} s of "
                    f"motion, base travelled {self.recording.path_length_m:.2f} m")
            if self.replanned:
                text += f", {self.recording.replans} replan{'s' if self.recording.replans != 1 else ''}"
            lines.append(text)
        return lines

    def to_json(self) -> dict:
        """The `plan`, `trajectory` and `satisfied` keys of SPEC section 6's `run` object, plus
        `conflicts` (groups of constraint objects, as `ground` writes them) when planning found some;
        with alternatives `chosen` (SPEC 8.3) and `alternative_plans` (each one's outcome); with
        replanning `replans` and `motion_s` (how long the robot actually moved)."""
        out = {"plan": self.plan.to_json()}
        if self.plan.conflicts:
            out["conflicts"] = [[c.to_dict() for c in conflict.constraints] for conflict in self.plan.conflicts]
        if self.alternatives is not None:
            out["chosen"] = self.chosen
            out["alternative_plans"] = self.alternatives.to_json()
        if self.recording is not None:
            out["trajectory"] = self.recording.to_json(self.record_hz)
            if self.recording.grasp is not None:  # SPEC 9.8: how a held object was held
                out["grasp"] = self.recording.grasp
            if self.replanned:
                out["replans"] = int(self.recording.replans)
                out["motion_s"] = round(self.recording.motion_s, 3)
        if self.notes:
            out["notes"] = list(self.notes)
        out["satisfied"] = self.satisfied
        return out


def run_constraints(scene: Scene, constraints: Sequence[Constraint], *, simulate_motion: bool = True,
                    html: str | Path | None = None, replan_period: float | None = None,
                    options: PlannerOptions | None = None, settle_s: float = 0.5,
                    record_hz: float = 20.0, alternatives: Sequence[Sequence[Constraint]] | None = None,
                    workers: int | None = None, speed: float = 1.0, grasp: str = "friction",
                    start_pose: Sequence[float] | None = None) -> RunOutcome:
    """Plan `constraints` in `scene`, simulate (or sample the plan), judge; exit 0, 3 or 4.

    With two or more `alternatives` (SPEC 8.3; `constraints` is then ignored), each is planned
    (`planning.alternatives`, in `workers` processes) and the one with the shortest planned motion
    executed; exit 3 only when none plans. Staged sets (SPEC 8.2) are judged stage by stage.
    """
    from drake_dcg.planning import manipulation

    if manipulation.is_manipulation_set(constraints) and not (alternatives is not None and len(alternatives) >= 2):
        outcome = run_manipulation(scene, constraints, simulate_motion=simulate_motion, html=html, settle_s=settle_s,
                                   record_hz=record_hz, grasp=grasp)
        if replan_period:
            outcome.notes = (*outcome.notes, "--replan is not applied to a pick-and-place set: its plan was "
                                             "tracked as made")
        return outcome
    world = WorldModel.from_scene(scene)
    if start_pose is not None:  # SPEC 9.7 "go back": `start` is where the last motion started, not here
        from dataclasses import replace as _with

        world = _with(world, start_pose=tuple(float(v) for v in start_pose))
    options = scaled_speed(options or PlannerOptions(settle_s=settle_s), speed)
    alts = None
    if alternatives is not None and len(alternatives) >= 2:
        alts = plan_alternatives(world, alternatives, options=options, workers=workers)
        result = alts.result
        constraints = list(dict.fromkeys(alternatives[alts.chosen] if alts.chosen is not None else alternatives[0]))
    else:
        constraints = list(dict.fromkeys(constraints))
        result = plan(world, constraints, options=options)
    done = dict(record_hz=record_hz, alternatives=alts, constraints=tuple(constraints),
                replanned=bool(replan_period))
    if not result.success:
        return RunOutcome(EXIT_NO_PLAN, result, **done)
    meshcat, paths = None, []
    if html is not None and simulate_motion:
        from drake_dcg.viz import new_meshcat

        meshcat = new_meshcat()  # without Drake's "Meshcat listening" INFO line
        # Where the base may end, shaded on the floor: stage by stage, objects as predicted then.
        ends = result.stage_ends or [result.duration_s + settle_s]
        worlds = [prediction.predict_world(world, t) for t in ends] if prediction.moving_names(world) else [world]
        paths = draw_stage_goal_regions(meshcat, worlds, constraints)
    if simulate_motion:
        recording = simulate(scene, result, settle_s=settle_s, record_hz=record_hz, replan_period=replan_period,
                             meshcat=meshcat, constraints=constraints, options=options, stage_region_paths=paths)
    else:
        recording = recording_from_plan(scene, result, settle_s=settle_s)
    if meshcat is not None:
        if callable(html):  # the caller frames and writes it
            html(meshcat)
        else:
            from drake_dcg.viz import frame_scene

            frame_scene(meshcat, world, constraints, alternatives or ())  # open on the robot and its goal
            atomic_write_text(html, meshcat.StaticHtml())
    verdict = judge(recording, constraints, scene)
    rtf = None
    if simulate_motion and recording.real_time_s > 0:
        rtf = float(recording.t[-1] / recording.real_time_s)
    return RunOutcome(EXIT_OK if verdict.satisfied else EXIT_UNSATISFIED, result, recording, verdict,
                      sim_real_time_factor=rtf, **done)


# -- pick and place (SPEC 9.8) ------------------------------------------------------------------

EXIT_REFUSED = 2


def run_manipulation(scene: Scene, constraints: Sequence[Constraint], *, simulate_motion: bool = True,
                     html=None, settle_s: float = 0.5, record_hz: float = 20.0,
                     grasp: str = "friction") -> RunOutcome:
    """Plan the set's picks and places (planning.manipulation), simulate them with the object held
    by friction between the fingers (SAP; `grasp="weld"` is a debugging option that welds it to
    the gripper while held), judge from the simulated poses: exit 0, 2 (refused: not graspable,
    not a surface, ...), 3 (no grasp, placement or motion) or 4 (judged unsatisfied; a slipped
    grasp names what was lost)."""
    from drake_dcg.planning import manipulation

    constraints = list(dict.fromkeys(constraints))
    done = dict(record_hz=record_hz, constraints=tuple(constraints))
    t0 = time.perf_counter()
    try:
        steps = manipulation.steps_from_constraints(constraints, scene)
        result = manipulation.ManipulationPlanner(scene).plan(steps)
    except manipulation.ManipulationError as e:
        failed = PlanResult(False, str(e), solve_s=time.perf_counter() - t0, constraints=tuple(constraints),
                            infeasible=[str(e)])
        return RunOutcome(e.exit_code, failed, **done)
    result.constraints = tuple(constraints)
    meshcat = None
    if html is not None and simulate_motion:
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()
    if simulate_motion:
        recording = simulate_manipulation(scene, result, settle_s=settle_s, record_hz=record_hz, meshcat=meshcat,
                                          grasp=grasp, constraints=constraints, steps=steps)
    else:
        recording = recording_from_plan(scene, result, settle_s=settle_s)
        _carry_in_plan(recording, scene, result)
    recording.phases = list(result.phases)
    recording.grasp = grasp
    if meshcat is not None:
        html(meshcat) if callable(html) else atomic_write_text(html, meshcat.StaticHtml())
    verdict = judge(recording, constraints, scene)
    rtf = float(recording.t[-1] / recording.real_time_s) if simulate_motion and recording.real_time_s > 0 else None
    notes = tuple(getattr(recording, "notes", ()) or ())
    if not verdict.satisfied:
        lost = _lost_objects(verdict)
        if lost:
            result.message = "; ".join(lost + list(notes))
    return RunOutcome(EXIT_OK if verdict.satisfied else EXIT_UNSATISFIED, result, recording, verdict,
                      sim_real_time_factor=rtf, notes=notes, **done)


def _lost_objects(verdict: Judgement) -> list[str]:
    """'blue_block slipped from the gripper ...' for each broken holding constraint."""
    why = dict(verdict.reasons)
    return [f"{v.constraint.child} was lost from the gripper at t={v.at_s:.2f} s ({why.get(v.constraint, '')})"
            for v in verdict.verdicts if not v.holds and v.constraint.relation == "holding"]


def _carry_in_plan(recording: Recording, scene: Scene, result) -> None:
    """--no-sim: a held object follows the planned gripper with the plan's own grasp (X_OG) from
    the end of its close phase to the start of its open phase, then rests where it was placed;
    the fingers' opening is the planned one."""
    from pydrake.math import RigidTransform, RotationMatrix

    from drake_dcg.scene.build import build_planning_plant

    pp = build_planning_plant(scene.robot, [], robot_pose=scene.robot_pose)
    plant, ctx = pp.plant, pp.plant_context
    G = plant.GetFrameByName("gripper", pp.robot_instance)
    half = {o.name: float(o.size[2]) / 2 for o in scene.objects}
    T = result.duration_s
    for name, (X_OG, t_on, t_off) in result.held_intervals.items():
        track = recording.objects_3d[name]
        for k, t in enumerate(recording.t):
            if t < t_on:
                continue
            if t < t_off:
                plant.SetPositions(ctx, result.positions(min(t, T)))
                X_WO = G.CalcPoseInWorld(ctx) @ X_OG.inverse()
            elif name in result.placements:
                x, y, yaw, z, _ = result.placements[name]
                X_WO = RigidTransform(RotationMatrix.MakeZRotation(yaw), [x, y, z])
            else:
                continue
            c = X_WO.multiply(np.array([0.0, 0.0, half[name]]))
            rpy = RollPitchYaw(X_WO.rotation()).vector()
            track[k] = [*c, *rpy]
            if name in recording.objects:
                recording.objects[name][k] = [c[0], c[1], rpy[2]]
    names = list(result.joint_names)
    fingers = [names.index(f) for f in ("finger_left_joint", "finger_right_joint") if f in names]
    if fingers:
        recording.fingers = np.array([float(np.sum(result.positions(min(t, T))[fingers])) for t in recording.t])


def simulate_manipulation(scene: Scene, result, *, settle_s: float = 0.5, record_hz: float = 20.0,
                          meshcat=None, grasp: str = "friction", constraints: Sequence[Constraint] = (),
                          steps=None) -> Recording:
    """Simulate a ManipulationResult: the trajectory drives base, arm and fingers; the objects nothing
    comes near stand welded where they are (sim_anchoring). With the plan's `steps`, a friction
    grasp that slips is retried once from the object's new pose (grasp_retry.SlipWatch); what
    happened is in `Recording.notes`."""
    if grasp not in ("friction", "weld"):
        raise ValueError(f"grasp must be 'friction' or 'weld', not {grasp!r}")
    from drake_dcg.sim_anchoring import untouched_objects

    weld = None
    if grasp == "weld":
        weld = {n: k for n, k in result.grasps.items()}
    anchored = untouched_objects(scene, result, constraints)
    watch = None
    if steps is not None and grasp == "friction":
        from drake_dcg.grasp_retry import SlipWatch

        def watch(parts):
            watchers.append(SlipWatch(scene, result, steps, parts))
            return watchers[-1]
    watchers: list = []
    recording = simulate(scene, result, settle_s=settle_s, record_hz=record_hz, meshcat=meshcat, weld_grasps=weld,
                         anchored=sorted(anchored), watch=watch)
    recording.notes = [n for w in watchers for n in w.notes]
    recording.replans = getattr(result, "replans", 0)
    return recording


def _grasp_welds(result) -> dict:
    """`"grasp": "weld"` (debugging only): per held object, X_OG of its grasp and the interval it is
    held in the plan (from the end of its close phase to the start of its open phase)."""
    out = {}
    for name, (X_OG, t_on, t_off) in getattr(result, "held_intervals", {}).items():
        out[name] = (X_OG, t_on, t_off)
    return out


def _switch_welds(parts, plant_context, welds: dict, t: float) -> None:
    for name, cid in parts.weld_constraints.items():
        _, t_on, t_off = welds[name]
        parts.plant.SetConstraintActiveStatus(plant_context, cid, t_on <= t < t_off)
