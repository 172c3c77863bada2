"""Where SPEC 9.1's sides and 9.3's between hold, numpy only (no Drake): the wedge beyond a face of
an object (in its own frame or as seen from where the robot started) and the band between two
objects. The planner (`relations`), conflicts, judge, regions and plots all measure with these."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drake_dcg import geometry, symbols
from drake_dcg.symbols import Constraint


class RegionError(ValueError):
    """A side / between that cannot be measured (names the constraint)."""


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else np.array([1.0, 0.0])


def _left(v) -> np.ndarray:
    """v turned +90 degrees."""
    return np.array([-v[1], v[0]])


def footprint_half_width(obj, axis) -> float:
    """Half-width of the object's footprint projected on a unit axis."""
    yaw = obj.pose[2]
    ex, ey = np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])
    return 0.5 * (obj.size[0] * abs(float(axis @ ex)) + obj.size[1] * abs(float(axis @ ey)))


@dataclass(frozen=True)
class SideAxes:
    """A side's wedge (SPEC 9.1): face axis a, lateral axis b, X's centre c, half-widths h_a, h_b."""

    c: np.ndarray
    a: np.ndarray
    b: np.ndarray
    h_a: float
    h_b: float

    def st(self, P) -> tuple[np.ndarray, np.ndarray]:
        d = np.asarray(P, float)[..., :2] - self.c
        return d @ self.a, d @ self.b

    def margin(self, P) -> np.ndarray:
        """> 0 inside the wedge: min(s - h_a, h_b + (s - h_a) - |t|) (metres, a signed margin)."""
        s, t = self.st(P)
        return np.minimum(s - self.h_a, self.h_b + (s - self.h_a) - np.abs(t))


def side_axes(obj, side: str, frame: str, start_xy) -> SideAxes:
    """The axes of a side of X: frame object, X's own (+x front, +y left); frame viewer, u from the
    robot's base at the start to X's centre (back +u, front -u, left u turned +90 degrees)."""
    c = np.array(obj.pose[:2], float)
    if frame == "object":
        yaw = obj.pose[2]
        fwd = np.array([math.cos(yaw), math.sin(yaw)])
        a = {"front": fwd, "back": -fwd, "left": _left(fwd), "right": -_left(fwd)}[side]
    else:
        if start_xy is None:
            raise RegionError("a viewer-frame side needs where the robot started")
        u = _unit(c - np.asarray(start_xy, float)[:2])
        a = {"back": u, "front": -u, "left": _left(u), "right": -_left(u)}[side]
    b = _left(a)
    return SideAxes(c, a, b, footprint_half_width(obj, a), footprint_half_width(obj, b))


@dataclass(frozen=True)
class BetweenBand:
    """SPEC 9.3's band: from a = c_X along e for L, |w| <= half_width, outside both footprints."""

    a: np.ndarray
    e: np.ndarray
    L: float
    half_width: float
    objects: tuple

    def margin(self, P, footprints: bool = True) -> np.ndarray:
        P = np.asarray(P, float)[..., :2]
        d = P - self.a
        s, w = d @ self.e, d @ _left(self.e)
        m = np.minimum(np.minimum(s, self.L - s), self.half_width - np.abs(w))
        if footprints:
            for o in self.objects:
                m = np.minimum(m, geometry.rect_distance(P, o.pose, o.size))
        return m


def between_band(obj, obj2) -> BetweenBand:
    a, b = np.array(obj.pose[:2], float), np.array(obj2.pose[:2], float)
    L = float(np.linalg.norm(b - a))
    return BetweenBand(a, _unit(b - a), L, symbols.BETWEEN_HALF_WIDTH_M, (obj, obj2))


def footprint_gap(obj, obj2) -> float:
    """Horizontal distance between two footprints (0 when they overlap): the width of the gap."""
    g = geometry
    if g.rects_overlap(obj.pose, obj.size, obj2.pose, obj2.size):
        return 0.0
    d1 = g.rect_distance(g.rect_corners(obj.pose, obj.size), obj2.pose, obj2.size).min()
    d2 = g.rect_distance(g.rect_corners(obj2.pose, obj2.size), obj.pose, obj.size).min()
    return float(min(d1, d2))


def region_margin(c: Constraint, P, obj, obj2, start_xy) -> np.ndarray:
    """SPEC margin of side / between at base point(s) P (> 0 holds), the expression applied."""
    if c.relation == "side":
        m = side_axes(obj, c.side, c.frame, start_xy).margin(P)
    elif c.relation == "between":
        if obj2 is None:
            raise RegionError(f"between needs its second object ({c.to_dict()})")
        m = between_band(obj, obj2).margin(P)
    else:
        raise RegionError(f"no region for relation '{c.relation}'")
    return m if c.expression == "active" else -m


def point_margins(world, c: Constraint, P) -> np.ndarray | None:
    """SPEC margin of a base position relation at base points P (N, 2), numpy (>= 0 holds; > 0 for
    the strict ones); None for relations that do not restrict the base position (facing, gripper)."""
    if c.parent != "base":
        return None
    o = world.object(c.child)
    a = c.expression == "active"
    if c.relation == "proximity":
        d = geometry.rect_distance(P, o.pose, o.size)
        return c.bound - d if a else d - c.bound
    if c.relation in ("half_plane_x", "half_plane_y"):
        v = geometry.to_local(P, o.pose)[..., 0 if c.relation == "half_plane_x" else 1]
        return v if a else -v
    if c.relation in ("side", "between"):
        return region_margin(c, P, o, world.object(c.child2) if c.child2 else None, world.start_xy)
    from drake_dcg.relations.registry import get as registered_relation

    spec = registered_relation(c.relation)
    if spec is not None and spec.draws_base_region:  # drake_dcg.relations: its own geometry
        m = spec.margins_at(c, np.reshape(P, (-1, 2)), o, world.object(c.child2) if c.child2 else None, world.start_xy)
        return m.reshape(np.shape(P)[:-1])
    return None


# How far inside its SPEC bound a waypoint of a once relation is chosen (planning margins).
_WAYPOINT_INSET = {"proximity": 0.2, "side": 0.15, "between": 0.12}


def once_waypoint(world, once_cs, path_cs, start_xy, goal_xy, step: float = 0.05,
                  clearance: float = 0.45) -> np.ndarray | None:
    """A base position where every once relation of a stage holds (inside its bound by a planning
    inset) with its path relations, clear of the objects, on the shortest detour from the start to
    the goal; None when the grid has none (SPEC 9.3: the waypoint of the stage's `once`)."""
    from drake_dcg import spatial

    x0, x1, y0, y1 = world.workspace
    xs, ys = np.arange(x0 + 0.35, x1 - 0.35 + 1e-9, step), np.arange(y0 + 0.35, y1 - 0.35 + 1e-9, step)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    P = np.stack([X.ravel(), Y.ravel()], axis=-1)
    inside = np.ones(len(P), dtype=bool)
    for c in list(once_cs) + list(path_cs):
        mg = point_margins(world, c, P)
        if mg is not None:
            inside &= mg >= (_WAYPOINT_INSET.get(c.relation, 0.1) if c in once_cs else 0.05)
    for r in (clearance, 0.8 * clearance, 0.65 * clearance):  # a narrow gap: as much room as it has
        ok = inside & ~spatial.points_near_footprints(P, list(world.objects), r)
        if ok.any():
            break
    if not ok.any():
        return None
    Q = P[ok]
    cost = np.linalg.norm(Q - np.asarray(start_xy)[:2], axis=1) + np.linalg.norm(Q - np.asarray(goal_xy)[:2], axis=1)
    for c in once_cs:  # through the gap, not along its edge: near the line of centres
        if c.relation == "between":
            band = between_band(world.object(c.child), world.object(c.child2))
            cost = cost + 4.0 * np.abs((Q - band.a) @ _left(band.e))
    return Q[int(np.argmin(cost))]
