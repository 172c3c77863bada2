"""Where to put a held object down (SPEC 9.8): placements sampled on a surface's top, inset,
clear of what already stands there, satisfying the stage's `on` / `proximity` / `side` / `between` constraints.

A placement is (x, y, yaw, bottom z) of the object's frame (footprint centre at its bottom).
The object keeps one of the surface's four axis-aligned yaws (the one nearest its current yaw
first), so it sits square on the top. On a surface, the centre lies inside the top inset by
0.02 m (or a quarter of the top's smaller extent, if less: SPEC 9.8's `on`), and when the
object's footprint fits it lies wholly on the top; nothing resting on the same surface is
within CLEAR_M. On the floor, nothing at all is within FLOOR_CLEAR_M (the robot must reach
past it). `near` keeps the footprints within the stated distance (0.15 m by default); `regions` keep the
object's centre REGION_MARGIN_M inside each side / between region (SPEC 9.1, 9.3 with the placed
object's centre as the point).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drake_dcg.geometry import rect_corners, rect_distance, rects_overlap

CLEAR_M = 0.02
FLOOR_CLEAR_M = 0.06
GRID_M = 0.03
FLOOR_REACH_M = 0.8   # floor placements are tried about this far from where the base stands first
NEAR_DEFAULT_M = 0.15
NEAR_MARGIN_M = 0.03   # aim this much inside the near distance (the simulated drop is not exact)
SURFACE_INSET_M = 0.02


@dataclass(frozen=True)
class PlacementGoal:
    """What the stage asks of the placement: the surface ("floor" or a name) and optionally an
    object to be near."""

    surface: str
    near: str | None = None
    near_distance: float = NEAR_DEFAULT_M
    # SPEC 9.8: side(X, Y, ...) / between(X, Y, Z) with X the placed object: its centre in the region.
    regions: tuple = ()
    start_xy: tuple = (0.0, 0.0)   # where the robot started (a viewer-frame side is seen from there)

    @property
    def extra(self) -> bool:
        return self.near is not None or bool(self.regions)

    @property
    def landmark(self) -> str | None:
        """The object the placement is about (near it, beside it, between it and another)."""
        return self.near or (self.regions[0].child if self.regions else None)

    def describe(self) -> str:
        text = f"on {self.surface}"
        if self.near:
            text += f", within {self.near_distance:.2f} m of {self.near}"
        for c in self.regions:
            text += f", {c.describe()}"
        return text


REGION_MARGIN_M = 0.02  # aim this far inside a side / between region (the simulated drop is not exact)


def _world_object(o):
    from drake_dcg.world import WorldObject

    return WorldObject(o.name, o.type, o.color, tuple(o.size), tuple(o.pose), tuple(getattr(o, "velocity", (0.0, 0.0))),
                       getattr(o, "rests_on", None), getattr(o, "mass", None), float(getattr(o, "z", 0.0)))


def region_margins(goal: PlacementGoal, objects: dict, xy) -> float:
    """The worst SPEC margin of the goal's side / between regions at the placed centre xy (> 0 holds)."""
    from drake_dcg.place_regions import region_margin

    worst = math.inf
    for c in goal.regions:
        o = _world_object(objects[c.child])
        o2 = _world_object(objects[c.child2]) if c.child2 else None
        worst = min(worst, float(region_margin(c, np.asarray(xy, float), o, o2, goal.start_xy)))
    return worst


def footprint_gap(pose_a, size_a, pose_b, size_b) -> float:
    """Horizontal distance between two oriented rectangles (0 when they overlap)."""
    if rects_overlap(pose_a, size_a, pose_b, size_b):
        return 0.0
    ca, cb = rect_corners(pose_a, size_a), rect_corners(pose_b, size_b)
    return float(min(np.min(rect_distance(ca, pose_b, size_b)), np.min(rect_distance(cb, pose_a, size_a))))


def centre_inset(top_size) -> float:
    """SPEC 9.8: the centre lies inside the top inset by 0.02 m, or a quarter of its smaller extent."""
    return min(SURFACE_INSET_M, 0.25 * min(float(top_size[0]), float(top_size[1])))


MAX_CANDIDATES = 40


def sample(objects: dict, bottoms: dict, supports: dict, name: str, goal: PlacementGoal,
           robot_xy=(0.0, 0.0), workspace=None, limit: int = MAX_CANDIDATES) -> list[tuple[float, float, float, float]]:
    """Placements of `name` satisfying `goal`, best first, at most `limit` (see the module docstring).

    Grid points are ranked first (nearest the robot and the top's centre) and tested in that
    order, so a wide floor costs only the tests of the candidates returned."""
    obj = objects[name]
    size = (float(obj.size[0]), float(obj.size[1]))
    yaw0 = float(obj.pose[2])
    if goal.surface == "floor":
        z = 0.0
        centre = objects[goal.landmark].pose[:2] if goal.landmark else robot_xy
        base_yaw = 0.0
        half = 1.2
        pts = [(centre[0] + dx, centre[1] + dy) for dx in np.arange(-half, half + 1e-9, 0.06)
               for dy in np.arange(-half, half + 1e-9, 0.06)]
        neighbours = [o for n, o in objects.items() if n != name]
        clear = FLOOR_CLEAR_M
    else:
        s = objects[goal.surface]
        z = float(bottoms[goal.surface]) + float(s.size[2])
        base_yaw = float(s.pose[2])
        centre = s.pose[:2]
        lim = [float(s.size[0]) / 2 - centre_inset(s.size) - 0.005, float(s.size[1]) / 2 - centre_inset(s.size) - 0.005]
        c, sn = math.cos(base_yaw), math.sin(base_yaw)
        pts = []
        for u in _axis(lim[0]):
            for v in _axis(lim[1]):
                pts.append((centre[0] + c * u - sn * v, centre[1] + sn * u + c * v))
        neighbours = [objects[n] for n, sup in supports.items() if sup == goal.surface and n != name]
        clear = CLEAR_M
    yaws = sorted((base_yaw + k * math.pi / 2 for k in range(4)),
                  key=lambda a: abs(math.remainder(a - yaw0, 2 * math.pi)))[:2]
    ref = np.asarray(robot_xy[:2], float)

    anchors = [np.mean([objects[c.child].pose[:2], objects[c.child2].pose[:2]], axis=0) if c.child2
               else np.asarray(objects[c.child].pose[:2], float) for c in goal.regions]

    def rank(p):
        d_robot = float(np.hypot(p[0] - ref[0], p[1] - ref[1]))
        if anchors:  # beside the object, or midway between the two
            return 0.2 * d_robot + sum(float(np.hypot(p[0] - a[0], p[1] - a[1])) for a in anchors)
        if goal.surface == "floor" and not goal.near:  # on the floor: about an arm's reach from the base
            return abs(d_robot - FLOOR_REACH_M)
        return d_robot + 0.5 * float(np.hypot(p[0] - centre[0], p[1] - centre[1]))

    pts.sort(key=rank)
    reach = 0.5 * math.hypot(*size) + clear
    near_r = [(o, 0.5 * math.hypot(float(o.size[0]), float(o.size[1]))) for o in neighbours]
    out = []
    for x, y in pts:
        if len(out) >= limit:
            break
        for yaw in yaws:
            pose = (float(x), float(y), float(yaw))
            if goal.surface != "floor":
                s = objects[goal.surface]
                fits = size[0] + 0.02 <= float(s.size[0]) and size[1] + 0.02 <= float(s.size[1])
                if fits:
                    corners = rect_corners(pose, size)
                    inside = rect_distance(corners, s.pose, (float(s.size[0]) - 0.02, float(s.size[1]) - 0.02))
                    if np.max(inside) > 1e-9:
                        continue
            elif workspace is not None:
                x0, x1, y0, y1 = workspace
                if not (x0 + 0.3 <= x <= x1 - 0.3 and y0 + 0.3 <= y <= y1 - 0.3):
                    continue
            if any(math.hypot(o.pose[0] - x, o.pose[1] - y) < reach + r
                   and rects_overlap(pose, size, o.pose, o.size, margin=clear / 2) for o, r in near_r):
                continue
            if goal.near is not None:
                y_obj = objects[goal.near]
                if footprint_gap(pose, size, y_obj.pose, y_obj.size) > goal.near_distance - NEAR_MARGIN_M:
                    continue
            if goal.regions and region_margins(goal, objects, (x, y)) < REGION_MARGIN_M:
                continue
            out.append((pose[0], pose[1], pose[2], z))
            break
    return out


def _axis(lim: float) -> list[float]:
    if lim <= 0:
        return [0.0]
    n = int(lim // GRID_M)
    return sorted({0.0, *(k * GRID_M for k in range(-n, n + 1))}, key=abs)
