"""A detour for the base when the straight line between two tucked configurations collides:
A* over a 0.1 m grid of base positions (checked lazily on the planning plant at the goal's yaw),
then shortcut to as few straight segments as the dense check allows."""
from __future__ import annotations

import heapq
import math

import numpy as np

CELL_M = 0.1
MARGIN_M = 1.5      # the grid covers the two ends' bounding box grown by this
MAX_EXPANSIONS = 4000  # a 0.1 m grid of about 4 x 6 m: around a couch between start and goal (pickplace seed 8)


def base_detour(P, q_a, q_b, *, clearance: float, check) -> list | None:
    """Waypoints (full q, the arm as in q_a) from q_a to q_b avoiding collisions, or None."""
    names = P.names
    ix, iy, iyaw = (names.index(n) for n in ("base_x", "base_y", "base_yaw"))
    a = np.array([q_a[ix], q_a[iy]])
    b = np.array([q_b[ix], q_b[iy]])
    lo = np.minimum(a, b) - MARGIN_M
    cache: dict = {}

    def q_at(p, yaw):
        q = np.array(q_a, float)
        q[ix], q[iy], q[iyaw] = p[0], p[1], yaw
        return q

    def free(cell) -> bool:
        if cell not in cache:
            p = lo + np.array(cell) * CELL_M
            # One yaw per cell (the goal's): the shortcut's dense line checks below judge the rest.
            cache[cell] = P.clearance(q_at(p, q_b[iyaw]), cap=clearance + 0.02)[0] >= clearance
        return cache[cell]

    def cell_of(p):
        return tuple(int(round(v)) for v in (np.asarray(p) - lo) / CELL_M)

    start, goal = cell_of(a), cell_of(b)
    hi = cell_of(np.maximum(a, b) + MARGIN_M)
    frontier = [(0.0, start)]
    came = {start: None}
    cost = {start: 0.0}
    expansions = 0
    while frontier and expansions < MAX_EXPANSIONS:
        _, cur = heapq.heappop(frontier)
        if cur == goal:
            break
        expansions += 1
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                nxt = (cur[0] + dx, cur[1] + dy)
                if (dx, dy) == (0, 0) or not (0 <= nxt[0] <= hi[0] and 0 <= nxt[1] <= hi[1]):
                    continue
                if nxt != goal and not free(nxt):
                    continue
                c = cost[cur] + math.hypot(dx, dy)
                if c < cost.get(nxt, math.inf):
                    cost[nxt] = c
                    came[nxt] = cur
                    heapq.heappush(frontier, (c + math.dist(nxt, goal), nxt))
    if goal not in came:
        return None
    cells = []
    cur = goal
    while cur is not None:
        cells.append(cur)
        cur = came[cur]
    cells.reverse()
    pts = [a] + [lo + np.array(c) * CELL_M for c in cells[1:-1]] + [b]
    total = sum(np.linalg.norm(pts[i + 1] - pts[i]) for i in range(len(pts) - 1)) or 1.0
    run, qs = 0.0, [np.array(q_a, float)]
    for i in range(1, len(pts)):
        run += float(np.linalg.norm(pts[i] - pts[i - 1]))
        yaw = q_a[iyaw] + (q_b[iyaw] - q_a[iyaw]) * run / total
        qs.append(q_at(pts[i], yaw))
    qs[-1] = np.array(q_b, float)
    # Shortcut: keep a waypoint only where the straight line past it collides.
    out, i = [], 0
    while i < len(qs) - 1:
        j = len(qs) - 1
        while j > i + 1 and not check(P, qs[i], qs[j], clearance, 0.02)[0]:
            j -= 1
        if not check(P, qs[i], qs[j], clearance, 0.02)[0]:
            return None
        out.append(qs[j])
        i = j
    return out
