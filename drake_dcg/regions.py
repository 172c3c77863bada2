"""Where constraints hold: the base positions that satisfy a set's terminal or
path relations on a grid (the paper's goal and admissible regions), for plots,
Meshcat replays and cheap feasibility checks. numpy only, except the drawing."""
from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np

from drake_dcg import geometry
from drake_dcg.relations.registry import get as registered_relation
from drake_dcg.symbols import Constraint, stage_constraints, stages_of
from drake_dcg.world import WorldModel


def base_region_mask(world: WorldModel, constraints: Iterable[Constraint], window: str,
                     xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Boolean grid: where the base origin satisfies every base position constraint of `window`.

    Orientation and gripper constraints do not restrict the base position and are ignored.
    """
    X, Y = np.meshgrid(xs, ys)
    pts = np.stack([X, Y], axis=-1)
    mask = np.ones(X.shape, dtype=bool)
    for c in constraints:
        if c.window != window or c.parent != "base":
            continue
        o = world.object(c.child)
        if c.relation == "proximity":
            d = geometry.rect_distance(pts, o.pose, o.size)
            mask &= (d <= c.bound) if c.expression == "active" else (d >= c.bound)
        elif c.relation in ("half_plane_x", "half_plane_y"):
            local = geometry.to_local(pts, o.pose)[..., 0 if c.relation == "half_plane_x" else 1]
            mask &= (local > 0) if c.expression == "active" else (local < 0)
        elif c.relation in ("side", "between"):  # SPEC 9.1 wedge, 9.3 band
            from drake_dcg.place_regions import point_margins

            mask &= point_margins(world, c, pts) > 0
        elif registered_relation(c.relation) is not None:  # drake_dcg.relations: its own geometry
            spec = registered_relation(c.relation)
            m = spec.margins_at(c, pts.reshape(-1, 2), o, world.object(c.child2) if c.child2 else None,
                                world.start_xy).reshape(X.shape)
            mask &= (m > 0) if spec.strict else (m >= 0)
    return mask


def goal_region_mesh(world: WorldModel, constraints: Sequence[Constraint], *, cell: float = 0.05,
                     z: float = 0.005) -> tuple[np.ndarray, np.ndarray] | None:
    """The goal region (terminal base constraints within the path ones) as a flat triangle mesh.

    Returns (vertices 3xN, faces 3xM) for Meshcat.SetTriangleMesh, or None when
    the set constrains no base position (e.g. only a gripper relation).
    """
    if not any(c.parent == "base" and c.window == "terminal" and c.relation != "orientation" for c in constraints):
        return None
    x0, x1, y0, y1 = world.workspace
    xs = np.arange(x0 + cell / 2, x1, cell)
    ys = np.arange(y0 + cell / 2, y1, cell)
    mask = base_region_mask(world, constraints, "terminal", xs, ys) & base_region_mask(world, constraints, "path",
                                                                                      xs, ys)
    iy, ix = np.nonzero(mask)
    if len(ix) == 0:
        return None
    h = cell / 2
    cx, cy = xs[ix], ys[iy]
    corners = np.stack([np.stack([cx - h, cy - h]), np.stack([cx + h, cy - h]),
                        np.stack([cx + h, cy + h]), np.stack([cx - h, cy + h])], axis=0)  # 4 x 2 x n
    n = len(ix)
    vertices = np.concatenate([corners[k] for k in range(4)], axis=1)  # 2 x 4n, corner-major
    vertices = np.vstack([vertices, np.full((1, 4 * n), z)])
    idx = np.arange(n)
    a, b, c, d = idx, idx + n, idx + 2 * n, idx + 3 * n
    faces = np.hstack([np.stack([a, b, c]), np.stack([a, c, d])])
    return vertices, faces


def draw_goal_region(meshcat, world: WorldModel, constraints: Sequence[Constraint],
                     path: str = "/drake_dcg/goal_region") -> bool:
    """Shade the goal region on the floor of a Meshcat scene; False if there is none to draw."""
    from pydrake.geometry import Rgba

    mesh = goal_region_mesh(world, constraints)
    if mesh is None:
        return False
    vertices, faces = mesh
    meshcat.SetTriangleMesh(path, vertices, faces, Rgba(0.3, 0.69, 0.31, 0.45))
    return True


def stage_sets(constraints: Sequence[Constraint]) -> list[tuple[int | None, list[Constraint]]]:
    """(stage, the constraints that hold in it) for each stage of a staged set (SPEC 8.2);
    [(None, the set)] for a set of one stage."""
    cs = list(constraints)
    K = stages_of(cs)
    if K < 2:
        return [(None, cs)]
    return [(k, stage_constraints(cs, k)) for k in range(1, K + 1)]


def stage_region_path(stage: int | None, root: str = "/drake_dcg/goal_region") -> str:
    return root if stage is None else f"{root}/stage_{stage}"


def draw_stage_goal_regions(meshcat, worlds: Sequence[WorldModel], constraints: Sequence[Constraint]) -> list[str]:
    """Shade each stage's goal region (stage k's objects as in worlds[k-1], i.e. predicted at t_k);
    returns the Meshcat paths drawn, one per stage that has a region (a set of one stage: the
    usual single region). The replay shows only the current stage's (`show_current_stage`)."""
    paths = []
    for k, cs in stage_sets(constraints):
        world = worlds[(k or 1) - 1] if len(worlds) >= (k or 1) else worlds[-1]
        path = stage_region_path(k)
        if draw_goal_region(meshcat, world, cs, path=path):
            paths.append(path)
    return paths


def show_current_stage(meshcat, paths: Sequence[str], stage_ends: Sequence[float]) -> None:
    """In the Meshcat recording, make stage k's region visible from t_(k-1) to t_k only (the last
    stays on); call between StartRecording and PublishRecording."""
    begin = 0.0
    for k, end in enumerate(stage_ends, 1):
        path = stage_region_path(k)
        if path not in paths:
            begin = end
            continue
        meshcat.SetProperty(path, "visible", k == 1, 0.0)
        if k > 1:
            meshcat.SetProperty(path, "visible", True, float(begin))
        if k < len(stage_ends):
            meshcat.SetProperty(path, "visible", False, float(end))
        begin = end
