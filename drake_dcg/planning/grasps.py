"""Grasp candidates from an object's box (SPEC 9.8): across its narrow horizontal axis, from
above and from the side (and, for an arm that needs it, the youbot's, pitched between the two),
kept when the open fingers clear everything, ranked.

A grasp is the gripper frame G in the object's frame O (X_OG): G's +z is the approach direction
(from the palm toward the fingertips), its +y the direction the fingers open along; the gripper
origin lies between the fingertips (SPEC section 2). Gripper dimensions per robot come from the
robots' SDF files (`GRIPPERS`). Ranking follows the spirit of RussTedrake/manipulation's
`clutter.py` grasp cost: prefer a grasp whose fingers close across the narrowest width, whose
approach is vertical for short objects and horizontal for tall ones, and whose approach comes
from the robot's side.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_dcg.geometry import rects_overlap
from drake_dcg.planning.reach_map import reach_score
from drake_dcg.scene.robots import CAPABILITIES

CLEARANCE_M = 0.01       # open fingers keep this far from every other object (planar test)
SUPPORT_CLEARANCE_M = 0.025  # fingertips this far above the support (SPEC 4: robot >= 0.02 m from it)
WIDTH_MARGIN_M = 0.02    # SPEC 9.8: graspable when the narrow width + 0.02 m <= the opening
PREGRASP_M = 0.10        # the straight-line approach starts this far back along the approach (default)


@dataclass(frozen=True)
class GripperSpec:
    """A robot's parallel gripper, in its gripper frame G (matches sdf/robots/*.sdf)."""

    opening_m: float        # widest opening between the finger pads
    finger_length_m: float  # along G's z
    tip_m: float            # fingertips this far beyond the gripper origin along G's z
    finger_width_m: float   # along G's x
    finger_thickness_m: float  # along G's y (each finger)
    palm_size: tuple[float, float, float]  # palm box (x, y, z), its front face at tip - finger_length
    payload_kg: float
    max_surface_m: float    # highest surface top it picks from / places on (SPEC 9.8)
    pitches_deg: tuple[float, ...] = ()  # angled approaches (degrees below horizontal) it also tries
    pregrasp_m: float = PREGRASP_M  # the straight-line approach starts this far back along the approach
    lift_m: float = 0.08      # the held object rises this far above where it rested

    @property
    def palm_front_m(self) -> float:
        """Distance from the gripper origin back to the palm's front face (along -z)."""
        return self.finger_length_m - self.tip_m


def _spec(robot: str, *dims, **arm) -> GripperSpec:
    cap = CAPABILITIES[robot]  # opening, payload and reach as data (scene/robots.py)
    return GripperSpec(cap.gripper_opening_m, *dims, cap.payload_kg, cap.reach_top_m, **arm)


# Finger length, tip beyond the origin, finger width and thickness, palm box: from the SDF files.
# The youbot's 5-dof arm holds its gripper straight down only up to about 0.25 m high (its
# pre-grasp higher still) and a horizontal gripper's wrist would meet the support, so it also
# grasps with the approach pitched below horizontal (its fingers still close across the narrow
# horizontal axis). A grasp's pitch stays while it carries and places, so the ranking prefers a
# pitch its arm reaches (reach_map.py) where it picks, lifts and places. Its pre-grasp is 0.08 m
# back and it lifts 0.05 m (SPEC 9.8's holding asks 0.03 m): both within its short reach.
GRIPPERS = {
    "mobile_manipulator": _spec("mobile_manipulator", 0.07, 0.015, 0.02, 0.015, (0.05, 0.14, 0.04)),
    "youbot": _spec("youbot", 0.05, 0.01, 0.015, 0.01, (0.04, 0.1, 0.03), pitches_deg=(60.0, 45.0, 30.0, 20.0, 10.0),
                    pregrasp_m=0.08, lift_m=0.05),
}


class NotGraspable(ValueError):
    """An object this robot cannot pick up; the message says why (width, mass or height)."""


@dataclass(frozen=True)
class Grasp:
    """One way to hold an object: X_OG, the finger opening before closing, and its cost."""

    kind: str               # "top", "side" or "angled" (approach pitched below horizontal)
    X_OG: RigidTransform
    open_half_m: float      # each finger's position (half the opening) while approaching
    width_m: float          # the object's width across the fingers
    cost: float
    reach: float = 1.0      # the reach map's score (0..1) at the heights it takes (pitched robots)

    def X_WG(self, X_WO: RigidTransform) -> RigidTransform:
        return X_WO @ self.X_OG

    def pregrasp_X_WG(self, X_WO: RigidTransform, back_m: float = PREGRASP_M) -> RigidTransform:
        """The gripper backed off along its approach axis (where the straight-line approach starts)."""
        return self.X_WG(X_WO) @ RigidTransform([0.0, 0.0, -back_m])


def gripper_spec(robot: str) -> GripperSpec:
    return GRIPPERS[robot]


def check_graspable(robot: str, obj, mass_kg: float, support_top_m: float) -> None:
    """SPEC 9.8's graspability; raises NotGraspable naming the width, the mass or the height."""
    g = GRIPPERS[robot]
    width = min(float(obj.size[0]), float(obj.size[1]))
    if width + WIDTH_MARGIN_M > g.opening_m + 1e-9:
        raise NotGraspable(f"{obj.name} is {width:.2f} m wide; the gripper opens {g.opening_m:.2f} m "
                           f"(it needs the width + {WIDTH_MARGIN_M:.2f} m)")
    if mass_kg > g.payload_kg + 1e-9:
        raise NotGraspable(f"{obj.name} weighs {mass_kg:.2f} kg; the robot carries at most {g.payload_kg:.2f} kg")
    if support_top_m > g.max_surface_m + 1e-9:
        raise NotGraspable(f"{obj.name} rests {support_top_m:.2f} m high; this robot picks from surfaces "
                           f"at most {g.max_surface_m:.2f} m high")


def object_X_WO(pose, bottom_z: float) -> RigidTransform:
    """The object's frame: footprint centre at its bottom, yaw from its planar pose."""
    x, y, yaw = (float(v) for v in pose)
    return RigidTransform(RotationMatrix.MakeZRotation(yaw), [x, y, float(bottom_z)])


def _frame(z_axis, y_axis, origin) -> RigidTransform:
    z = np.asarray(z_axis, float) / np.linalg.norm(z_axis)
    y = np.asarray(y_axis, float) / np.linalg.norm(y_axis)
    x = np.cross(y, z)
    return RigidTransform(RotationMatrix(np.column_stack([x, y, z])), np.asarray(origin, float))


def candidates(robot: str, obj) -> list[Grasp]:
    """Every geometric grasp of `obj`'s box (object frame), before clearance and ranking."""
    g = GRIPPERS[robot]
    sx, sy, h = (float(v) for v in obj.size)
    out = []
    for axis, width, length in ((1, sy, sx), (0, sx, sy)):  # fingers close along object y, then x
        if width + WIDTH_MARGIN_M > g.opening_m + 1e-9:
            continue
        open_half = min(g.opening_m / 2, width / 2 + WIDTH_MARGIN_M)
        y_dir = np.eye(3)[axis]
        # From above: fingertips well down the sides, above the support, palm clear of the top.
        tip_z = max(SUPPORT_CLEARANCE_M, h - min(g.finger_length_m - 0.01, 0.7 * h))
        origin_z = max(tip_z + g.tip_m, h - g.palm_front_m + CLEARANCE_M)
        for flip in (1.0, -1.0):
            out.append(Grasp("top", _frame([0, 0, -1], flip * y_dir, [0, 0, origin_z]), open_half, width, 0.0))
        # From the side: approach along the other horizontal axis, palm clear of the near face.
        along = np.eye(3)[1 - axis]
        z_side = min(max(0.5 * h, g.palm_size[0] / 2 + SUPPORT_CLEARANCE_M), h - 0.01)
        depth = min(0.0, g.palm_front_m - CLEARANCE_M - length / 2)  # origin this far short of the centre
        for sign in (1.0, -1.0):
            approach = sign * along
            origin = approach * depth + np.array([0.0, 0.0, z_side])
            out.append(Grasp("side", _frame(approach, y_dir, origin), open_half, width, 0.0))
        for pitch in g.pitches_deg:
            out.extend(_angled(g, math.radians(pitch), along, y_dir, h, open_half, width))
    return out


def _angled(g: GripperSpec, pitch: float, along, y_dir, h: float, open_half: float, width: float) -> list[Grasp]:
    """Grasps approaching along `along` (either way) pitched `pitch` below horizontal: the origin
    on the object's vertical centre line, as low as keeps the fingertips' lowest corner
    SUPPORT_CLEARANCE_M above the support, and at least 0.01 m below the object's top."""
    lowest = g.tip_m * math.sin(pitch) + 0.5 * g.finger_width_m * math.cos(pitch)
    z = min(max(0.5 * h, SUPPORT_CLEARANCE_M + lowest + 0.002), h - 0.01)
    out = []
    for sign in (1.0, -1.0):
        approach = sign * math.cos(pitch) * np.asarray(along, float) + np.array([0.0, 0.0, -math.sin(pitch)])
        out.append(Grasp("angled", _frame(approach, y_dir, [0.0, 0.0, z]), open_half, width, 0.0))
    return out


def _finger_footprints(robot: str, grasp: Grasp, X_WO: RigidTransform, back_m: float):
    """Planar rectangles (pose, size) and height ranges swept by the open fingers and the palm from
    `back_m` behind the grasp to the grasp (a conservative box per part, axis-aligned in G)."""
    g = GRIPPERS[robot]
    parts = []
    half_span = grasp.open_half_m + g.finger_thickness_m
    # (x range, y range, z range) in G: the open fingers and the palm's front slab.
    for x0, x1, y0, y1, z0, z1 in (
            (-g.finger_width_m / 2, g.finger_width_m / 2, -half_span, half_span,
             g.tip_m - g.finger_length_m - back_m, g.tip_m),
            (-g.palm_size[0] / 2, g.palm_size[0] / 2, -g.palm_size[1] / 2, g.palm_size[1] / 2,
             -g.palm_front_m - g.palm_size[2] - back_m, -g.palm_front_m)):
        corners = np.array([[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)])
        W = np.array([(X_WO @ grasp.X_OG).multiply(c) for c in corners])
        lo, hi = W.min(axis=0), W.max(axis=0)
        parts.append(((float((lo[0] + hi[0]) / 2), float((lo[1] + hi[1]) / 2), 0.0),
                      (float(hi[0] - lo[0]), float(hi[1] - lo[1])), float(lo[2]), float(hi[2])))
    return parts


def clears(robot: str, grasp: Grasp, X_WO: RigidTransform, others, bottoms: dict[str, float],
           support_top: float) -> bool:
    """Whether the open fingers and palm, along the approach and at the grasp, keep CLEARANCE_M from
    every object in `others` (WorldObject-like with pose, size; `bottoms` their bottom heights) and
    stay above the support's top."""
    for pose, size, z0, z1 in _finger_footprints(robot, grasp, X_WO, GRIPPERS[robot].pregrasp_m):
        if z0 < support_top + SUPPORT_CLEARANCE_M - 0.002:
            return False
        for o in others:
            b = bottoms.get(o.name, 0.0)
            if z0 > b + float(o.size[2]) + CLEARANCE_M or z1 < b - CLEARANCE_M:
                continue
            if rects_overlap(pose, size, o.pose, o.size, margin=CLEARANCE_M / 2):
                return False
    return True


def pitch_deg(grasp: Grasp) -> float:
    return math.degrees(math.asin(min(1.0, max(-1.0, -float(grasp.X_OG.rotation().col(2)[2])))))


def ranked(robot: str, obj, X_WO: RigidTransform, others, bottoms: dict[str, float], support_top: float,
           robot_xy=None, place_top: float | None = None) -> list[Grasp]:
    """The grasps whose open fingers clear everything, cheapest first.

    Cost: the width across the fingers (narrow first), the approach (top for objects shorter
    than the fingers, side for taller ones), and for side grasps the angle between the approach
    and the direction from the robot to the object. A robot with pitched approaches (the youbot)
    ranks by how much of its reach map holds the grasp's pitch at the heights the gripper takes
    while picking, lifting and (`place_top`, when known) placing.
    """
    g = GRIPPERS[robot]
    h = float(obj.size[2])
    out = []
    for c in candidates(robot, obj):
        if not clears(robot, c, X_WO, others, bottoms, support_top):
            continue
        cost = 2.0 * c.width_m / g.opening_m
        score = 1.0
        tall = h > 1.5 * g.finger_length_m
        if g.pitches_deg:
            z = float(c.X_OG.translation()[2])
            heights = [support_top + z, support_top + z + g.lift_m]
            heights += [place_top + z + 0.01] if place_top is not None else []
            pitches = (90.0, *g.pitches_deg)
            score = min(reach_score(robot, pitches, g.pregrasp_m, round(pitch_deg(c)), hz) for hz in heights)
            cost += 3.0 * (1.0 - score)
        elif c.kind == "top":
            cost += 1.0 if tall else 0.0
        else:
            cost += 0.0 if tall else 1.0
        if c.kind != "top":
            if robot_xy is not None:
                to_obj = X_WO.translation()[:2] - np.asarray(robot_xy[:2], float)
                a = (X_WO.rotation() @ c.X_OG.rotation()).col(2)[:2]
                if np.linalg.norm(to_obj) > 1e-6:
                    cos = float(np.dot(a, to_obj) / (np.linalg.norm(a) * np.linalg.norm(to_obj)))
                    cost += 0.5 * (1.0 - cos)
        out.append(Grasp(c.kind, c.X_OG, c.open_half_m, c.width_m, cost, score))
    out.sort(key=lambda c: c.cost)
    return out


def yaw_of(X: RigidTransform) -> float:
    R = X.rotation().matrix()
    return math.atan2(R[1, 0], R[0, 0])
