"""Where moving objects will be (SPEC section 1: objects with a velocity glide).

The model is the one the scene promises: a free object glides at constant
velocity until its footprint meets another object's footprint, where it
stops (a lower bound on what contact does; replanning covers the rest).
Pure numpy: no Drake here, so the planner, the judge and the systems share it.
"""
from __future__ import annotations

import functools
from dataclasses import replace

import numpy as np

from drake_dcg.geometry import rects_overlap
from drake_dcg.world import WorldModel, WorldObject

# Resolution of the contact search along a glide [s].
_STEP_S = 0.05


def is_moving(obj: WorldObject, eps: float = 1e-6) -> bool:
    return abs(obj.velocity[0]) > eps or abs(obj.velocity[1]) > eps


def moving_names(world: WorldModel) -> tuple[str, ...]:
    return tuple(o.name for o in world.objects if is_moving(o))


@functools.lru_cache(maxsize=256)
def stop_time(world: WorldModel, name: str, horizon_s: float = 60.0) -> float:
    """Time at which `name` first meets a static object's footprint (inf if never within horizon)."""
    obj = world.object(name)
    if not is_moving(obj):
        return 0.0
    others = [o for o in world.objects if o.name != name and not is_moving(o)]
    if not others:
        return float("inf")
    v = np.array(obj.velocity)
    for t in np.arange(_STEP_S, horizon_s + _STEP_S, _STEP_S):
        pose = (obj.pose[0] + v[0] * t, obj.pose[1] + v[1] * t, obj.pose[2])
        if any(rects_overlap(pose, obj.size, o.pose, o.size) for o in others):
            return float(t - _STEP_S)
    return float("inf")


def predict_pose(world: WorldModel, name: str, t: float, stops: dict[str, float] | None = None) -> tuple:
    """Pose (x, y, yaw) of `name` after t seconds."""
    obj = world.object(name)
    if not is_moving(obj) or t <= 0:
        return tuple(obj.pose)
    ts = stop_time(world, name) if stops is None or name not in stops else stops[name]
    tt = min(t, ts)
    return (obj.pose[0] + obj.velocity[0] * tt, obj.pose[1] + obj.velocity[1] * tt, obj.pose[2])


def predict_world(world: WorldModel, t: float) -> WorldModel:
    """The world after t seconds; moving objects keep their velocity until they stop."""
    objs = []
    for o in world.objects:
        if is_moving(o):
            ts = stop_time(world, o.name)
            pose = predict_pose(world, o.name, t, {o.name: ts})
            vel = o.velocity if t < ts else (0.0, 0.0)
            objs.append(replace(o, pose=tuple(float(x) for x in pose), velocity=tuple(vel)))
        else:
            objs.append(o)
    return replace(world, objects=tuple(objs))


def swept_poses(world: WorldModel, name: str, times) -> np.ndarray:
    """Poses (N, 3) of `name` at the given times (its swept region, sampled)."""
    ts = stop_time(world, name)
    return np.array([predict_pose(world, name, float(t), {name: ts}) for t in np.atleast_1d(times)])


def settle_duration(solve, duration0: float, *, tol_s: float = 0.1, max_iter: int = 5):
    """Fixed-point iteration for a moving target: predict at T, solve, T <- the plan's duration.

    `solve(T)` returns (result, duration) for targets predicted at T seconds;
    stops when the duration changes by less than tol_s. Returns the last result
    and the T it was predicted at.
    """
    T = float(duration0)
    result, used = None, T
    for _ in range(max_iter):
        result, duration = solve(T)
        used = T
        if duration is None or abs(duration - T) < tol_s:
            break
        T = float(duration)
    return result, used
