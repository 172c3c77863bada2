"""Shortest base paths on the conflict checker's 5 cm grid (scipy.sparse.csgraph Dijkstra).

Two users: the staged planner's look-ahead (`planner._lookahead_goals` chooses every
stage's goal cell with the whole path through all stages in view) and `bench planning`'s
lower bound (the shortest collision-free path through a plan's own stage goals). The grid
is `conflicts._grid` (the cells the admissible-set check evaluates), so a cell mask from
`conflicts._grid_feasible` indexes it directly. A cell is free when the base origin there
keeps `radius` from every object footprint (objects grown by the robot's footprint).
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from drake_dcg import spatial
from drake_dcg.planning.conflicts import GRID_STEP_M, _grid
from drake_dcg.world import WorldModel

_EPS = 1e-9  # weight of a virtual source edge with no offset (csgraph drops explicit zeros)


def free_cells(world: WorldModel, radius: float, objects: Sequence | None = None) -> np.ndarray:
    """Mask over the grid: cells whose base origin keeps `radius` from every object footprint."""
    P = _grid(world)
    return ~spatial.points_near_footprints(P, list(world.objects) if objects is None else list(objects), radius)


class FreeGrid:
    """8-connected free cells of the workspace grid and shortest path lengths between them."""

    def __init__(self, world: WorldModel, radius: float, *, objects: Sequence | None = None,
                 blocked: np.ndarray | None = None):
        """`objects` (default: every object of `world`) are grown by `radius`; `blocked` (a mask
        over the grid, e.g. cells where a path constraint fails) is closed as well."""
        self.P = _grid(world)
        x0, x1, y0, y1 = world.workspace
        self.x0, self.y0, self.h = x0, y0, GRID_STEP_M
        self.shape = (len(np.arange(x0, x1 + 1e-9, GRID_STEP_M)), len(np.arange(y0, y1 + 1e-9, GRID_STEP_M)))
        self.free = free_cells(world, radius, objects)
        if blocked is not None:
            self.free &= ~np.asarray(blocked, bool)
        self.n = len(self.P)
        self._rows, self._cols, self._w = self._edges()
        self._graph = csr_matrix((self._w, (self._rows, self._cols)), shape=(self.n, self.n))

    def _edges(self):
        nx, ny = self.shape
        idx = np.arange(self.n).reshape(nx, ny)
        free = self.free.reshape(nx, ny)
        rows, cols, ws = [], [], []
        for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
            a = idx[0:nx - di, max(0, -dj):ny - max(0, dj)]   # (i, j) and its neighbour (i + di, j + dj)
            b = idx[di:nx, max(0, dj):ny + min(0, dj)]
            ok = free.ravel()[a.ravel()] & free.ravel()[b.ravel()]
            w = self.h * math.hypot(di, dj)
            rows += [a.ravel()[ok], b.ravel()[ok]]
            cols += [b.ravel()[ok], a.ravel()[ok]]
            ws.append(np.full(2 * int(ok.sum()), w))
        return np.concatenate(rows), np.concatenate(cols), np.concatenate(ws)

    # -- cells -----------------------------------------------------------------------
    def cell(self, xy) -> int:
        """The free cell nearest a point (its own cell when free)."""
        xy = np.asarray(xy, float)[:2]
        i = int(np.clip(round((xy[0] - self.x0) / self.h), 0, self.shape[0] - 1))
        j = int(np.clip(round((xy[1] - self.y0) / self.h), 0, self.shape[1] - 1))
        k = i * self.shape[1] + j
        if self.free[k]:
            return k
        cand = np.flatnonzero(self.free)
        if not len(cand):
            return k
        return int(cand[np.argmin(np.linalg.norm(self.P[cand] - xy, axis=1))])

    def snap(self, xy) -> tuple[int, float]:
        """(nearest free cell, straight distance from the point to it)."""
        k = self.cell(xy)
        return k, float(np.linalg.norm(self.P[k] - np.asarray(xy, float)[:2]))

    # -- distances ---------------------------------------------------------------------
    def distances_from(self, sources: Sequence[int], offsets: Sequence[float] | None = None,
                       predecessors: bool = False):
        """Shortest path length from the nearest source (plus its offset) to every cell (inf where
        unreachable); with `predecessors`, also each cell's predecessor (-9999 at a source)."""
        sources = np.asarray(sources, dtype=int)
        off = np.zeros(len(sources)) if offsets is None else np.asarray(offsets, float)
        keep = np.isfinite(off)
        sources, off = sources[keep], off[keep]
        if not len(sources):
            out = np.full(self.n, np.inf)
            return (out, np.full(self.n, -9999)) if predecessors else out
        v = self.n  # a virtual node joined to every source with its offset
        g = csr_matrix((np.concatenate([self._w, off + _EPS]),
                        (np.concatenate([self._rows, np.full(len(sources), v)]),
                         np.concatenate([self._cols, sources]))), shape=(self.n + 1, self.n + 1))
        if predecessors:
            d, pred = dijkstra(g, directed=True, indices=v, return_predecessors=True)
            pred = pred[:self.n].copy()
            pred[pred == v] = -9999
            return d[:self.n] - _EPS, pred
        d = dijkstra(g, directed=True, indices=v)
        return d[:self.n] - _EPS

    def distance(self, a, b) -> float:
        """Shortest collision-free length from point a to point b (each snapped to a free cell,
        the snap distances added); inf when the grid has no path."""
        ka, da = self.snap(a)
        kb, db = self.snap(b)
        if ka == kb:
            return float(np.linalg.norm(np.asarray(b, float)[:2] - np.asarray(a, float)[:2]))
        d = dijkstra(self._graph, directed=True, indices=ka)
        return float(d[kb]) + da + db

    def through(self, points: Sequence) -> float:
        """Shortest collision-free length through the points in their order (8-connected grid)."""
        return float(sum(self.distance(a, b) for a, b in zip(points[:-1], points[1:])))

    def path(self, a, b) -> np.ndarray | None:
        """The shortest grid path from a to b as points (a, free cell centres, b), pulled taut: each
        point joined to the farthest later one it sees in a straight free line, so the length is
        not the 8-connected grid's (up to 8 % longer than straight in the open); None: no path."""
        ka, _ = self.snap(a)
        kb, _ = self.snap(b)
        _, pred = dijkstra(self._graph, directed=True, indices=ka, return_predecessors=True)
        if ka != kb and pred[kb] < 0:
            return None
        cells = [kb]
        while cells[-1] != ka:
            cells.append(int(pred[cells[-1]]))
        pts = np.vstack([np.asarray(a, float)[:2], self.P[cells[::-1]], np.asarray(b, float)[:2]])
        taut, i = [pts[0]], 0
        while i < len(pts) - 1:
            j = len(pts) - 1
            while j > i + 1 and not self.sees(pts[i], pts[j]):
                j -= 1
            taut.append(pts[j])
            i = j
        return np.array(taut)

    def sees(self, a, b) -> bool:
        """Whether the straight segment a-b crosses only free cells (sampled at a quarter cell)."""
        n = max(int(np.ceil(np.linalg.norm(np.asarray(b) - np.asarray(a)) / (0.25 * self.h))), 1)
        u = np.linspace(0.0, 1.0, n + 1)[1:-1, None]
        if not len(u):
            return True
        pts = np.asarray(a)[None, :] + u * (np.asarray(b) - np.asarray(a))[None, :]
        i = np.clip(np.rint((pts[:, 0] - self.x0) / self.h).astype(int), 0, self.shape[0] - 1)
        j = np.clip(np.rint((pts[:, 1] - self.y0) / self.h).astype(int), 0, self.shape[1] - 1)
        return bool(self.free[i * self.shape[1] + j].all())

    def shortest_through(self, points: Sequence) -> float:
        """Length of the shortest collision-free path through the points in order, pulled taut
        (`path`); inf when a leg has no path."""
        total = 0.0
        for a, b in zip(points[:-1], points[1:]):
            p = self.path(a, b)
            if p is None:
                return math.inf
            total += float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        return total


def through_sets(grid: FreeGrid, start, sets: Sequence[np.ndarray]) -> tuple[float, list[int]]:
    """The shortest path from `start` through one cell of each mask of `sets` in order (the cells
    free), by dynamic programming backward: to_go over the grid is the length from a cell on
    through the remaining sets, one multi-source Dijkstra per set whose sources start at the
    next set's to_go. Returns (length, the cell chosen in each set); (inf, []) when none."""
    K = len(sets)
    masks = [np.asarray(m, bool) & grid.free for m in sets]
    if not all(m.any() for m in masks):
        return math.inf, []
    to_go = np.zeros(grid.n)
    preds = [None] * K
    for k in range(K - 1, -1, -1):
        src = np.flatnonzero(masks[k])
        to_go, preds[k] = grid.distances_from(src, to_go[src], predecessors=True)
    first, snap = grid.snap(start)
    if not np.isfinite(to_go[first]):
        return math.inf, []
    chosen, at = [], first
    for k in range(K):
        at = source_of(preds[k], at)
        chosen.append(at)
    return float(to_go[first]) + snap, chosen


def source_of(pred: np.ndarray, k: int) -> int:
    """The source cell a shortest path to cell k starts from (following `predecessors`)."""
    while pred[k] != -9999:
        k = int(pred[k])
    return k
