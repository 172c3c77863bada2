"""Where a robot's arm can hold its gripper at a given approach pitch: a small reachability map.

The youbot's 5-dof arm reaches a pitched gripper only in a narrow band of heights, and a grasp's
pitch stays fixed while the object is carried and put down, so the grasp ranking (grasps.py)
prefers a pitch the arm reaches both where the object rests and where it goes. The map counts,
per (pitch, gripper height), the distances ahead of the base at which inverse kinematics on the
robot's own planning plant (no obstacles but the ground, base fixed, 0.024 m clear) puts the
gripper there and also at its pre-grasp (backed off along the approach). It is derived from the
robot's SDF, so it is cached (derived_cache, keyed by the SDF and this module's source) and built
once per machine (about 17 s of CPU for the youbot).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

HEIGHTS_M = tuple(round(0.04 + 0.04 * k, 2) for k in range(14))   # gripper origin heights 0.04 .. 0.56
AHEAD_M = tuple(round(0.2 + 0.04 * k, 2) for k in range(13))     # distances ahead of the base centre
FORMAT = 2
CLEARANCE_M = 0.024  # from the ground and itself, as manipulation.ARM_CLEARANCE_M


def _build(robot: str, pitches: tuple[float, ...], back_m: float, clearance_m: float) -> dict:
    from pydrake.math import RotationMatrix
    from pydrake.multibody.inverse_kinematics import InverseKinematics
    from pydrake.solvers import SnoptSolver

    from drake_dcg.scene.build import build_planning_plant
    from drake_dcg.scene.models import nominal_positions

    pp = build_planning_plant(robot, [])
    plant, ctx = pp.plant, pp.plant_context
    G = plant.GetFrameByName("gripper", pp.robot_instance)
    start = {}
    for ji in plant.GetJointIndices():
        j = plant.get_joint(ji)
        if j.num_positions():
            start[j.name()] = j.position_start()
    nominal = np.zeros(plant.num_positions())
    for n, v in nominal_positions(robot).items():
        if n in start:
            nominal[start[n]] = v
    fixed = [start[n] for n in ("base_x", "base_y", "base_yaw")]
    solver = SnoptSolver()

    def reaches(p, R) -> bool:
        ik = InverseKinematics(plant, ctx, with_joint_limits=True)
        q, prog = ik.q(), ik.get_mutable_prog()
        for i in fixed:
            prog.AddBoundingBoxConstraint(0.0, 0.0, q[i])
        ik.AddPositionConstraint(G, np.zeros(3), plant.world_frame(), p - 0.002, p + 0.002)
        ik.AddOrientationConstraint(G, RotationMatrix(), plant.world_frame(), R, 0.02)
        ik.AddMinimumDistanceLowerBoundConstraint(clearance_m, clearance_m + 0.05)  # the ground, itself
        prog.AddQuadraticErrorCost(np.eye(len(nominal)) * 0.01, nominal, q)
        return solver.Solve(prog, nominal).is_success()

    table, ahead = {}, {}
    for pitch in pitches:
        a = math.radians(pitch)
        z_axis = np.array([math.cos(a), 0.0, -math.sin(a)])
        y_axis = np.array([0.0, 1.0, 0.0])
        R = RotationMatrix(np.column_stack([np.cross(y_axis, z_axis), y_axis, z_axis]))
        counts, middles = [], []
        for z in HEIGHTS_M:
            xs = [x for x in AHEAD_M if reaches(np.array([x, 0.0, z]), R)
                  and reaches(np.array([x, 0.0, z]) - back_m * z_axis, R)]
            counts.append(len(xs))
            middles.append(float(np.mean(xs)) if xs else None)
        table[str(float(pitch))] = counts
        ahead[str(float(pitch))] = middles
    return {"format": FORMAT, "robot": robot, "heights": list(HEIGHTS_M), "counts": table, "ahead": ahead}


@lru_cache(maxsize=None)
def reach_map(robot: str, pitches: tuple[float, ...], back_m: float) -> dict:
    """{"heights": [...], "counts": {pitch: [how many sampled distances ahead reach, per height]},
    "ahead": {pitch: [the middle of those distances, or None, per height]}} for `robot`."""
    from drake_dcg import derived_cache
    from drake_dcg.planning import reach_map as this
    from drake_dcg.scene.models import robot_sdf_text

    key = derived_cache.digest(robot_sdf_text(robot), repr((pitches, back_m, HEIGHTS_M, AHEAD_M, CLEARANCE_M, FORMAT)),
                               derived_cache.source_digest([this]))
    return derived_cache.cached(f"reach_map_{robot}", key, lambda: _build(robot, pitches, back_m, CLEARANCE_M))


def reach_score(robot: str, pitches: tuple[float, ...], back_m: float, pitch: float, height_m: float) -> float:
    """The fraction (0..1) of sampled distances ahead of the base at which the arm holds the
    gripper at `pitch` degrees `height_m` high (linear between the sampled heights)."""
    m = reach_map(robot, pitches, back_m)
    counts = m["counts"].get(str(float(pitch)))
    if counts is None:
        return 0.0
    hs = m["heights"]
    return float(np.interp(height_m, hs, counts, left=counts[0], right=0.0)) / len(AHEAD_M)


def reach_ahead(robot: str, pitches: tuple[float, ...], back_m: float, pitch: float, height_m: float) -> float | None:
    """The middle of the distances ahead of the base centre at which the arm holds the gripper at
    `pitch` degrees at the sampled height nearest `height_m` where it does (None if it never does):
    where a base should stand."""
    m = reach_map(robot, pitches, back_m)
    middles = m["ahead"].get(str(float(pitch)))
    if middles is None:
        return None
    known = [(abs(h - height_m), x) for h, x in zip(m["heights"], middles) if x is not None]
    return min(known)[1] if known else None
