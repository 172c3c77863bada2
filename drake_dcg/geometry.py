"""Planar geometry on oriented footprint rectangles (no Drake): the cheap
queries the world model, scene validation and the judge share."""
from __future__ import annotations

import math

import numpy as np


def rotation(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def to_local(p_W, pose) -> np.ndarray:
    """A world point (x, y) expressed in the frame of a planar pose (x, y, yaw)."""
    x, y, yaw = pose
    d = np.asarray(p_W, dtype=float)[..., :2] - np.array([x, y])
    c, s = math.cos(yaw), math.sin(yaw)
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


def rect_distance(p_W, pose, size_xy) -> np.ndarray | float:
    """Horizontal distance from point(s) to an oriented rectangle; 0 inside (SPEC d(p, X))."""
    local = to_local(p_W, pose)
    half = np.asarray(size_xy[:2], dtype=float) / 2.0
    excess = np.maximum(np.abs(local) - half, 0.0)
    return np.linalg.norm(excess, axis=-1)


def box_distance_3d(p_W, pose, size) -> np.ndarray | float:
    """3-D distance from point(s) to an object's box resting on the ground (z in [0, h])."""
    p = np.asarray(p_W, dtype=float)
    local = to_local(p, pose)
    half = np.asarray(size[:2], dtype=float) / 2.0
    exy = np.maximum(np.abs(local) - half, 0.0)
    z = p[..., 2]
    ez = np.maximum(np.maximum(-z, z - size[2]), 0.0)
    return np.sqrt(exy[..., 0] ** 2 + exy[..., 1] ** 2 + ez**2)


def rect_corners(pose, size_xy) -> np.ndarray:
    hx, hy = size_xy[0] / 2.0, size_xy[1] / 2.0
    local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    return local @ rotation(pose[2]).T + np.array(pose[:2])


def corners_outside(corners, bounds) -> bool:
    """Whether any of `corners` (rect_corners) lies outside the box [x0, x1] x [y0, y1]."""
    x0, x1, y0, y1 = bounds
    return bool(corners[:, 0].min() < x0 or corners[:, 0].max() > x1
                or corners[:, 1].min() < y0 or corners[:, 1].max() > y1)


def rects_overlap(pose_a, size_a, pose_b, size_b, margin: float = 0.0) -> bool:
    """Separating-axis test for two oriented rectangles (margin grows both)."""
    ca = rect_corners(pose_a, (size_a[0] + 2 * margin, size_a[1] + 2 * margin))
    cb = rect_corners(pose_b, (size_b[0] + 2 * margin, size_b[1] + 2 * margin))
    for yaw in (pose_a[2], pose_b[2]):
        for axis in rotation(yaw).T:
            pa, pb = ca @ axis, cb @ axis
            if pa.max() <= pb.min() or pb.max() <= pa.min():
                return False
    return True


def angle_to(pose, target_xy) -> float:
    """Angle [rad, 0..pi] between a pose's +x axis and the direction to a target point."""
    dx, dy = target_xy[0] - pose[0], target_xy[1] - pose[1]
    a = math.atan2(dy, dx) - pose[2]
    return abs(math.atan2(math.sin(a), math.cos(a)))
