"""A grasp that slips in the simulation is tried again once from the object's new pose (SPEC 9.8).

`SlipWatch` is the `watch` of `execution.simulate` for a pick-and-place: at every sample while an
object is held by the plan (from the end of its close phase to the start of its open phase) it
reads the simulated gripper origin and the object's box; when the origin is more than
HOLDING_GRIPPER_M from the box the grasp has slipped. The robot then stops where it is with its
fingers open until the object lies still (at most SETTLE_MAX_S), the scene is read back from the
simulation (every free object's pose, what each rests on), and the remaining steps (the pick of
that object and everything after it) are planned again from the robot's measured joints; the
simulation tracks the new plan from there. A second slip, an object that came to rest tilted or
on nothing a scene can say, or a replan that fails ends the motion: the run is judged as it is
(exit 4, `execution._lost_objects` names what was lost) and `notes` say what happened.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from pydrake.math import RollPitchYaw
from pydrake.trajectories import PiecewisePolynomial

from drake_dcg import manipulation_judge as mj
from drake_dcg import symbols as sym

SETTLE_MAX_S = 2.0      # the longest the robot waits for a dropped object to lie still
TILT_MAX_DEG = 10.0     # a dropped object lying more tilted than this is not picked again
ON_TOP_M = 0.015        # a dropped object's bottom this close to a surface's top rests on it
RETRIES = 1


class SlipWatch:
    """Watches the held object's grasp in a running simulation; retries a slipped one once."""

    def __init__(self, scene, result, steps, parts, *, retries: int = RETRIES):
        self.scene, self.result, self.steps, self.parts = scene, result, list(steps), parts
        self.retries = retries
        self.size = {o.name: tuple(float(v) for v in o.size) for o in scene.objects}
        self.plant = parts.plant
        self.G = self.plant.GetFrameByName("gripper", parts.robot_instance)
        self.names = list(result.joint_names)
        self.joints = [self.plant.GetJointByName(n, parts.robot_instance) for n in self.names]
        self.slipped: tuple[str, float] | None = None   # (object, time) while waiting for it to settle
        self.history: list[tuple[float, np.ndarray]] = []
        self.notes: list[str] = []
        self.ended = False

    # -- reading the simulation ------------------------------------------------------------

    def _pose3(self, ctx, name: str) -> np.ndarray:
        X = self.plant.EvalBodyPoseInWorld(ctx, self.parts.object_body(name))
        c = X.multiply(np.array([0.0, 0.0, self.size[name][2] / 2]))
        return np.array([*c, *RollPitchYaw(X.rotation()).vector()])

    def _q(self, ctx) -> np.ndarray:
        return np.array([j.GetOnePosition(ctx) for j in self.joints])

    def _held_now(self, t: float) -> str | None:
        for name, (_, t_on, t_off) in self.result.held_intervals.items():
            if t_on + 0.1 <= t < t_off:
                return name
        return None

    # -- the watch ---------------------------------------------------------------------------

    def __call__(self, t: float, ctx, source) -> float | None:
        if self.ended:
            return None
        if self.slipped is None:
            name = self._held_now(t)
            if name is None or name not in self.parts.object_instances:
                return None
            gap = mj.box_distance(self.G.CalcPoseInWorld(ctx).translation(), self._pose3(ctx, name), self.size[name])
            if gap <= sym.HOLDING_GRIPPER_M:
                return None
            if self.retries <= 0:
                self.notes.append(f"{name} slipped from the gripper again at t={t:.2f} s (a slipped grasp is retried once)")
                return self._stop(t, ctx, source)
            self.retries -= 1
            self.slipped, self.history = (name, t), []
            self.notes.append(f"{name} slipped from the gripper at t={t:.2f} s")
            self._hold(t, ctx, source, open_fingers=True)
            return t + SETTLE_MAX_S + 5.0  # keep simulating while it settles and the retry is planned
        name, t_slip = self.slipped
        p = self._pose3(ctx, name)
        self.history.append((t, p))
        before = [(tt, pp) for tt, pp in self.history if tt <= t - 0.2]
        still = bool(before) and np.linalg.norm(p[:3] - before[-1][1][:3]) / (t - before[-1][0]) <= sym.AT_REST_MPS
        if not still and t - t_slip < SETTLE_MAX_S:
            return None
        return self._retry(t, ctx, source, name, t_slip)

    def _hold(self, t: float, ctx, source, open_fingers: bool) -> None:
        q = self._q(ctx)
        if open_fingers:
            for i, n in enumerate(self.names):
                if n.startswith("finger_"):
                    q[i] = self.joints[i].position_upper_limits()[0]
        # The fingers open over 1 s; then the pose is held (a trajectory source holds its last value).
        source.UpdateTrajectory(PiecewisePolynomial.FirstOrderHold(
            [t, t + 1.0, t + 1e4], np.column_stack([self._q(ctx), q, q])))

    def _stop(self, t: float, ctx, source) -> float:
        self.ended = True
        self._hold(t, ctx, source, open_fingers=False)
        self._end_stages(t)
        return t

    def _end_stages(self, t: float) -> None:
        r = self.result
        if r.stage_ends:
            r.stage_ends = [min(e, t) for e in r.stage_ends]
        r.phases = [p for p in r.phases if p.t0 < t]
        if r.phases:
            r.phases[-1] = replace(r.phases[-1], t1=min(r.phases[-1].t1, t))

    def _retry(self, t: float, ctx, source, name: str, t_slip: float) -> float:
        from drake_dcg.planning import manipulation
        from drake_dcg.scene.schema import SceneError, parse_scene

        self.slipped = None
        p = self._pose3(ctx, name)
        tilt = math.degrees(mj.tilt(p))
        if tilt > TILT_MAX_DEG:
            self.notes.append(f"{name} came to rest tilted {tilt:.0f} deg: not picked up again")
            return self._stop(t, ctx, source)
        try:
            scene = parse_scene(self._scene_now(ctx), f"{self.scene.source} (as simulated at t={t:.2f} s)")
        except SceneError as e:
            self.notes.append(f"{name} came to rest where the scene cannot say what it stands on ({e})")
            return self._stop(t, ctx, source)
        k = next((i for i, s in enumerate(self.steps) if isinstance(s, manipulation.Pick) and s.obj == name), None)
        if k is None:
            return self._stop(t, ctx, source)
        try:
            new = manipulation.ManipulationPlanner(scene).plan(self.steps[k:], q_start=self._q(ctx))
        except manipulation.ManipulationError as e:
            self.notes.append(f"picking {name} up again from where it fell failed: {e}")
            return self._stop(t, ctx, source)
        self.notes.append(f"picked {name} up again from where it came to rest (t={t:.2f} s, replanned in "
                          f"{new.solve_s:.2f} s)")
        self._splice(t, t_slip, new)
        traj = new.trajectory
        traj.shiftRight(t)
        source.UpdateTrajectory(traj)
        return t + new.duration_s

    def _splice(self, t: float, t_slip: float, new) -> None:
        """The result describes what is now executed: phases, grasps and the stages ended before the
        slip as they were, then the new plan's (its last stage ends for the stages still open)."""
        r = self.result
        shift = lambda p: replace(p, t0=p.t0 + t, t1=p.t1 + t)  # noqa: E731
        ends = list(r.stage_ends or [])
        done = [e for e in ends if e <= t_slip]
        new_ends = [e + t for e in (new.stage_ends or [new.duration_s])]
        r.phases = [p for p in r.phases if p.t0 < t]
        if r.phases:
            r.phases[-1] = replace(r.phases[-1], t1=min(r.phases[-1].t1, t))
        r.phases = r.phases + [shift(p) for p in new.phases]
        for n, (X, a, b) in new.held_intervals.items():
            r.held_intervals[n] = (X, a + t, b + t)
        r.grasps.update(new.grasps)
        r.placements.update(new.placements)
        if ends:
            r.stage_ends = done + new_ends[len(new_ends) - (len(ends) - len(done)):]
        r.duration_s = t + new.duration_s
        r.replans = getattr(r, "replans", 0) + 1

    def _scene_now(self, ctx) -> dict:
        """The scene as the simulation has it now: free objects at their simulated planar poses,
        each resting on the surface its bottom touches (or the floor)."""
        doc = self.scene.to_dict()
        poses = {n: self._pose3(ctx, n) for n in self.parts.object_instances if n in self.size}
        by_name = {o.name: o for o in self.scene.objects}
        for o in doc["objects"]:
            p = poses.get(o["name"])
            if p is None:
                continue
            x, y, yaw = mj.planar(p)
            o["pose"] = [x, y, yaw]
            o.pop("rests_on", None)
            b = mj.bottom(p, self.size[o["name"]])
            if b <= ON_TOP_M:
                continue
            for s, q in poses.items():
                if s == o["name"] or not by_name[s].is_surface:
                    continue
                if abs(mj.top(q, self.size[s]) - b) <= ON_TOP_M and mj.box_distance(
                        [p[0], p[1], mj.top(q, self.size[s]) - 1e-4], q, self.size[s]) <= 1e-3:
                    o["rests_on"] = s
                    break
            else:
                o["rests_on"] = "?"  # on nothing a scene can name: parse_scene refuses it
        return doc
