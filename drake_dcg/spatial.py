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

In small scenes (fewer than SCAN_BELOW objects) the same answers come from numpy scans over
every object (the same exact distances, so the same masks, bit for bit): cheaper than a tree
there, and a `ground` or `run` in such a scene never imports scipy.spatial (issue 24).
"""
from __future__ import annotations

import functools
import math
from typing import Sequence

import numpy as np

from drake_dcg import geometry

# Below this many objects a landmark's region column, or the points near some footprint, are
# computed over every object or point (numpy, the same exact distances): cheaper than building a
# tree, and grounding or planning in a small scene then never imports scipy.spatial.
SCAN_BELOW = 64
SCAN_PAIRS = 1_000_000  # point pairs below which a nearest-point query is a numpy scan


def _kdtree(points: np.ndarray, **kwargs):
    """scipy's cKDTree, imported when a tree is built (scipy.spatial's import is a tenth of a second)."""
    from scipy.spatial import cKDTree

    return cKDTree(points, **kwargs)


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

    @functools.cached_property
    def tree(self):
        """The cKDTree over the centres (None without objects), built on first use."""
        return _kdtree(self.centers) if len(self.objects) else None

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


def nearest_distances(points: np.ndarray, queries: np.ndarray) -> np.ndarray:
    """For each query point, the distance to the nearest of `points` (cKDTree(points).query(queries)[0]):
    a numpy scan when points x queries is small (the same sums of squares, so the same values),
    else the tree."""
    points = np.asarray(points, float)
    queries = np.asarray(queries, float)
    if len(points) * len(queries) <= SCAN_PAIRS:
        diff = queries[:, None, :] - points[None, :, :]
        return np.sqrt(np.min((diff * diff).sum(axis=-1), axis=1))
    return _kdtree(points).query(queries)[0]


def points_near_footprints(P: np.ndarray, objects: Sequence, distance: float, *, inclusive: bool = True) -> np.ndarray:
    """Mask over points P (N, 2): footprint distance to SOME object <= distance (< when not inclusive).

    The same answer as `any(rect_distance(P, o) <= distance for o in objects)`,
    computed per object only on the points of its neighbourhood (a cKDTree over P).
    """
    P = np.asarray(P, float).reshape(-1, 2)
    mask = np.zeros(len(P), dtype=bool)
    if not len(P) or not len(objects):
        return mask
    if len(objects) < SCAN_BELOW:  # every point for each object: the same distances, no tree (nor scipy) needed
        for o in objects:
            d = geometry.rect_distance(P, o.pose, o.size)
            mask |= (d <= distance) if inclusive else (d < distance)
        return mask
    tree = _kdtree(P, balanced_tree=False, compact_nodes=False)
    reach = [distance + half_diagonal(o.size) + 1e-9 for o in objects]
    hits = tree.query_ball_point(np.array([o.pose[:2] for o in objects], float), reach)
    for o, idx in zip(objects, hits):
        if not idx:
            continue
        idx = np.asarray(idx, dtype=int)
        d = geometry.rect_distance(P[idx], o.pose, o.size)
        mask[idx[(d <= distance) if inclusive else (d < distance)]] = True
    return mask


class RegionTable:
    """Which objects' centres lie in each landmark's SPEC region, computed per landmark on demand.

    Indexing as the dense boolean array it replaces: `table[r, :, j]` is the
    column over subjects of relation `relations[r]` for landmark j (never the
    landmark itself). A column is computed when first asked for, from the
    subjects the index says can be near landmark j (near, front, back, left,
    right need d <= near_m); "far" is every other object except those the
    index finds within far_m and that really are. Grounding asks for the few
    landmarks its phrases name, so a scene of n objects costs O(n) per
    landmark used instead of O(n^2) pairs up front.
    """

    def __init__(self, objects: Sequence, relations: Sequence[str], near_m: float, far_m: float,
                 index: FootprintIndex | None = None):
        self.index = index or FootprintIndex(objects)
        self.relations = tuple(relations)
        self.near_m, self.far_m = float(near_m), float(far_m)
        self.n = len(self.index)
        self._columns: dict[int, dict[str, np.ndarray]] = {}
        self.shape = (len(self.relations), self.n, self.n)

    def _column(self, j: int) -> dict[str, np.ndarray]:
        col = self._columns.get(j)
        if col is not None:
            return col
        n, ix = self.n, self.index
        landmark = ix.objects[j]
        reach = max(self.near_m, self.far_m)
        if n < SCAN_BELOW:  # every other object: a superset of the tree's answer, the same columns
            cand = np.array([i for i in range(n) if i != j], dtype=int)
        else:
            cand = [i for i in ix.tree.query_ball_point(ix.centers[j], reach + ix.radii[j] + 1e-9) if i != j]
            cand = np.asarray(cand, dtype=int)
        near = np.zeros(n, bool)
        far = np.ones(n, bool)
        far[j] = False
        xs = np.zeros(n)
        ys = np.zeros(n)
        if len(cand):
            local = geometry.to_local(ix.centers[cand], landmark.pose)
            half = np.asarray(landmark.size[:2], float) / 2.0
            d = np.linalg.norm(np.maximum(np.abs(local) - half, 0.0), axis=-1)
            near[cand] = d <= self.near_m
            far[cand] = d >= self.far_m
            xs[cand], ys[cand] = local[:, 0], local[:, 1]
        col = {"near": near, "far": far, "front": near & (xs > 0), "back": near & (xs < 0),
               "left": near & (ys > 0), "right": near & (ys < 0)}
        self._columns[j] = col
        return col

    def __getitem__(self, key):
        if not (isinstance(key, tuple) and len(key) == 3):
            raise IndexError("RegionTable is indexed as table[relation, subjects, landmark]")
        r, i, j = key
        rel = self.relations[int(r)]
        col = self._column(int(j)).get(rel)
        col = col.copy() if col is not None else np.zeros(self.n, bool)
        return col[i]

    def dense(self) -> np.ndarray:
        """The full (relations, subjects, landmarks) array (tests and small scenes)."""
        out = np.zeros(self.shape, bool)
        for j in range(self.n):
            for r in range(len(self.relations)):
                out[r, :, j] = self[r, :, j]
        return out
