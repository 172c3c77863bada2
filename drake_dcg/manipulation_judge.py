"""SPEC 9.8's manipulation relations judged from simulated poses (`Recording.objects_3d`, the
gripper origin, the fingers): holding, on, an object near another, and the rule that objects
the set does not move shift at most 0.02 m.

Every margin is >= 0 when the relation holds; a relation with several conditions reports its
worst condition's margin (metres; tilt in radians, speed in m/s), and `why` names it.
"""
from __future__ import annotations

import math

import numpy as np
from pydrake.math import RollPitchYaw

from drake_dcg import symbols as sym
from drake_dcg.planning.placements import footprint_gap


def _R(rpy) -> np.ndarray:
    return RollPitchYaw(*[float(v) for v in rpy]).ToRotationMatrix().matrix()


def box_distance(p, pose3, size) -> float:
    """3-D distance from point p to the oriented box (centre, roll, pitch, yaw; size); 0 inside."""
    c = np.asarray(pose3[:3], float)
    local = _R(pose3[3:6]).T @ (np.asarray(p, float) - c)
    d = np.maximum(np.abs(local) - np.asarray(size, float) / 2, 0.0)
    return float(np.linalg.norm(d))


def bottom(pose3, size) -> float:
    """Lowest point of the oriented box."""
    R = _R(pose3[3:6])
    return float(pose3[2] - 0.5 * np.sum(np.abs(R[2, :]) * np.asarray(size, float)))


def top(pose3, size) -> float:
    R = _R(pose3[3:6])
    return float(pose3[2] + 0.5 * np.sum(np.abs(R[2, :]) * np.asarray(size, float)))


def tilt(pose3) -> float:
    """Angle between the object's +z and the world's +z (rad)."""
    return float(math.acos(max(-1.0, min(1.0, _R(pose3[3:6])[2, 2]))))


def planar(pose3) -> tuple[float, float, float]:
    R = _R(pose3[3:6])
    return float(pose3[0]), float(pose3[1]), float(math.atan2(R[1, 0], R[0, 0]))


def speed(recording, name: str, k: int) -> float:
    """The object's speed around sample k (central difference of its box centre)."""
    P = recording.objects_3d[name]
    t = recording.t
    a, b = max(k - 2, 0), min(k + 2, len(t) - 1)
    if b == a or t[b] == t[a]:
        return 0.0
    return float(np.linalg.norm(P[b, :3] - P[a, :3]) / (t[b] - t[a]))


class ManipulationJudge:
    """Margins of holding / on / object-near constraints on one recording of one scene."""

    def __init__(self, recording, scene):
        self.rec = recording
        self.scene = scene
        self.size = {o.name: tuple(float(v) for v in o.size) for o in scene.objects}
        self.support = {o.name: (getattr(o, "rests_on", None) or sym.FLOOR) for o in scene.objects}
        from drake_dcg.world import WorldModel

        self.world = WorldModel.from_scene(scene)

    def _pose(self, name: str, k: int):
        return self.rec.objects_3d[name][k]

    def gripper_gap(self, name: str, k: int) -> float:
        return box_distance(self.rec.gripper[k], self._pose(name, k), self.size[name])

    def rest_bottom(self, name: str, k: int) -> float:
        """Where X last rested before sample k: its bottom at the last sample released (gripper
        >= 0.05 m from its box) and still."""
        for i in range(k, -1, -1):
            if self.gripper_gap(name, i) >= sym.RELEASED_M and speed(self.rec, name, i) <= sym.AT_REST_MPS:
                return bottom(self._pose(name, i), self.size[name])
        return bottom(self._pose(name, 0), self.size[name])

    def holding(self, name: str, k: int) -> tuple[float, str]:
        g = sym.HOLDING_GRIPPER_M - self.gripper_gap(name, k)
        lift = bottom(self._pose(name, k), self.size[name]) - self.rest_bottom(name, k) - sym.HOLDING_LIFT_M
        if g < lift:
            return g, f"the gripper origin is {self.gripper_gap(name, k):.3f} m from {name}'s box"
        return lift, f"{name} is {lift + sym.HOLDING_LIFT_M:.3f} m above where it rested"

    def surface_top(self, surface: str, k: int) -> float:
        if surface == sym.FLOOR:
            return 0.0
        return top(self._pose(surface, k), self.size[surface])

    def resting_on(self, name: str, surface: str, k: int, centre_inside: bool = True) -> tuple[float, str]:
        """SPEC 9.8 on(X, Y): height, centre inside the inset top, tilt, released, at rest."""
        p = self._pose(name, k)
        parts = []
        gap = bottom(p, self.size[name]) - self.surface_top(surface, k)
        parts.append((sym.ON_HEIGHT_M - abs(gap), f"{name}'s bottom is {gap:+.3f} m from {surface}'s top"))
        if centre_inside and surface != sym.FLOOR:
            ys = self.size[surface]
            inset = min(sym.ON_INSET_M, 0.25 * min(ys[0], ys[1]))
            spose = planar(self._pose(surface, k))
            c, s = math.cos(spose[2]), math.sin(spose[2])
            dx, dy = p[0] - spose[0], p[1] - spose[1]
            u, v = c * dx + s * dy, -s * dx + c * dy
            inside = min(ys[0] / 2 - inset - abs(u), ys[1] / 2 - inset - abs(v))
            parts.append((inside, f"{name}'s centre is {-inside:.3f} m outside {surface}'s inset top"))
        tl = tilt(p)
        parts.append((math.radians(sym.ON_TILT_DEG) - tl, f"{name} is tilted {math.degrees(tl):.1f} deg"))
        rel = self.gripper_gap(name, k) - sym.RELEASED_M
        parts.append((rel, f"the gripper is {rel + sym.RELEASED_M:.3f} m from {name} (not released)"))
        v = speed(self.rec, name, k)
        parts.append((sym.AT_REST_MPS - v, f"{name} moves at {v:.3f} m/s"))
        return min(parts, key=lambda m: m[0])

    def near(self, c, k: int) -> tuple[float, str]:
        """proximity(X, Y) with X an object: footprints within the bound, X resting where Y rests."""
        x, y = c.parent, c.child
        px, py = planar(self._pose(x, k)), planar(self._pose(y, k))
        gap = footprint_gap(px, self.size[x][:2], py, self.size[y][:2])
        bound = c.bound
        m = (bound - gap) if c.expression == "active" else (gap - bound)
        surface = self.support.get(y, sym.FLOOR)
        rest = self.resting_on(x, surface, k, centre_inside=False)
        if m < rest[0]:
            return m, f"{x} is {gap:.3f} m from {y}"
        return rest

    def _object_at(self, name: str, k: int):
        from dataclasses import replace

        return replace(self.world.object(name), pose=planar(self._pose(name, k)))

    def region(self, c, k: int) -> tuple[float, str]:
        """side(X, Y, ...) / between(X, Y, Z) with X an object: X's centre in the region (SPEC 9.1,
        9.3 with X's centre as the point), X resting on the surface Y rests on."""
        from drake_dcg.place_regions import region_margin

        x = c.parent
        p = planar(self._pose(x, k))
        m = float(region_margin(c, np.array(p[:2]), self._object_at(c.child, k),
                                self._object_at(c.child2, k) if c.child2 else None, self.world.start_xy))
        rest = self.resting_on(x, self.support.get(c.child, sym.FLOOR), k, centre_inside=False)
        if m < rest[0]:
            return m, f"{x}'s centre is {-m:.3f} m outside the region" if m < 0 else f"{x} is {m:.3f} m inside"
        return rest

    def margin(self, c, k: int) -> tuple[float, str]:
        if c.relation == "holding":
            return self.holding(c.child, k)
        if c.relation == "on":
            return self.resting_on(c.parent, c.child, k)
        if c.relation == "proximity" and sym.is_object_parent(c.parent):
            return self.near(c, k)
        if c.relation in ("side", "between") and sym.is_object_parent(c.parent):
            return self.region(c, k)
        return math.nan, f"the judge has no rule for {c.describe()}"

    def unmoved_shifts(self, moved: set[str]) -> dict[str, float]:
        """Largest displacement of each object the set does not move (SPEC 9.8: at most 0.02 m)."""
        out = {}
        for n, P in self.rec.objects_3d.items():
            if n in moved:
                continue
            out[n] = float(np.max(np.linalg.norm(P[:, :3] - P[0, :3], axis=1))) if len(P) else 0.0
        return out


def is_manipulation(c) -> bool:
    return c.relation in sym.MANIPULATION_RELATIONS or sym.is_object_parent(c.parent)
