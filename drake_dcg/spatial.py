"""A spatial index over object footprints (scipy's cKDTree), so that large scenes cost
what the objects near a query cost, not what every object costs.

Grounding asks "which objects can be near this one?" (landmark relations,
superlatives over relations), the planner and the conflict finder ask "which
grid points are too close to some object?". Answered by scanning every object
these grow with n^2 (pairs) or n x points; here the tree returns the few
candidates within reach, and the exact footprint distance (geometry.py, SPEC
d(p, X)) is computed for those only. Conservative by construction: a candidate
is dropped only when its centre is farther than the query distance plus the
largest footprint half-diagonal, which no footprint can then reach. No Drake.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
from scipy.spatial import cKDTree

from drake_dcg import geometry


def half_diagonal(size) -> float:
    """Radius of the disc around an object's centre that holds its footprint."""
    return 0.5 * math.hypot(float(size[0]), float(size[1]))


class FootprintIndex:
    """cKDTree over object centres, with each footprint's half-diagonal for exact pruning."""

    def __init__(self, objects: Sequence):
        self.objects = tuple(objects)
        self.names = tuple(o.name for o in self.objects)
        self.index = {n: i for i, n in enumerate(self.names)}
        self.centers = np.array([o.pose[:2] for o in self.objects], float).reshape(-1, 2)
        self.radii = np.array([half_diagonal(o.size) for o in self.objects], float)
        self.r_max = float(self.radii.max()) if len(self.radii) else 0.0
        self.tree = cKDTree(self.centers) if len(self.objects) else None

    def __len__(self) -> int:
        return len(self.objects)

    def candidates_near_point(self, p, distance: float) -> list[int]:
        """Indices of objects whose footprint MAY be within `distance` of point p (a superset)."""
        if self.tree is None:
            return []
        idx = self.tree.query_ball_point(np.asarray(p, float)[:2], distance + self.r_max)
        return [i for i in idx if np.hypot(*(self.centers[i] - np.asarray(p, float)[:2])) - self.radii[i] <= distance]

    def near_point(self, p, distance: float) -> list[str]:
        """Names of objects whose footprint is within `distance` of point p (SPEC d(p, X) <= distance)."""
        out = []
        for i in self.candidates_near_point(p, distance):
            o = self.objects[i]
            if geometry.rect_distance(np.asarray(p, float)[:2], o.pose, o.size) <= distance:
                out.append(o.name)
        return out

    def candidate_pairs(self, distance: float) -> np.ndarray:
        """(i, j) index pairs, i < j, whose footprints MAY come within `distance` (centre test on
        half-diagonals: a superset of the true pairs, in O(n + pairs))."""
        if self.tree is None or len(self.objects) < 2:
            return np.zeros((0, 2), dtype=int)
        pairs = self.tree.query_pairs(distance + 2 * self.r_max, output_type="ndarray")
        if len(pairs) == 0:
            return pairs.reshape(0, 2)
        d = np.linalg.norm(self.centers[pairs[:, 0]] - self.centers[pairs[:, 1]], axis=1)
        keep = d - self.radii[pairs[:, 0]] - self.radii[pairs[:, 1]] <= distance
        return pairs[keep]

    def neighbours(self, distance: float) -> list[set[int]]:
        """For each object, the indices of the others whose footprint may be within `distance` of it."""
        out: list[set[int]] = [set() for _ in self.objects]
        for i, j in self.candidate_pairs(distance):
            out[int(i)].add(int(j))
            out[int(j)].add(int(i))
        return out


def points_near_footprints(P: np.ndarray, objects: Sequence, distance: float, *, inclusive: bool = True) -> np.ndarray:
    """Mask over points P (N, 2): footprint distance to SOME object <= distance (< when not inclusive).

    The same answer as `any(rect_distance(P, o) <= distance for o in objects)`,
    computed per object only on the points of its neighbourhood (a cKDTree over P).
    """
    P = np.asarray(P, float).reshape(-1, 2)
    mask = np.zeros(len(P), dtype=bool)
    if not len(P) or not len(objects):
        return mask
    tree = cKDTree(P, balanced_tree=False, compact_nodes=False)
    reach = [distance + half_diagonal(o.size) + 1e-9 for o in objects]
    hits = tree.query_ball_point(np.array([o.pose[:2] for o in objects], float), reach)
    for o, idx in zip(objects, hits):
        if not idx:
            continue
        idx = np.asarray(idx, dtype=int)
        d = geometry.rect_distance(P[idx], o.pose, o.size)
        mask[idx[(d <= distance) if inclusive else (d < distance)]] = True
    return mask
