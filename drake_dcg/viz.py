"""Top-down pictures in the manner of the paper's Figure 1: objects, the goal
region (where the terminal base constraints hold) shaded, the admissible region
of the path constraints, and the trajectory."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import numpy as np

from drake_dcg import geometry
from drake_dcg.jsonio import atomic_write
from drake_dcg.regions import base_region_mask
from drake_dcg.relations.registry import RegisteredNames
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel


# Relations that say where the base may stand; orientation (facing) and gripper relations do not.
BASE_POSITION_RELATIONS = ("proximity", "half_plane_x", "half_plane_y", "side", "between")
BASE_POSITION_RELATIONS = RegisteredNames(BASE_POSITION_RELATIONS, "base_position")  # and registered ones
ONCE_COLOUR = "#03a9f4"  # SPEC 9.3: where a once relation holds (the robot passes through it)


def has_base_goal(constraints: Sequence[Constraint]) -> bool:
    """Whether a set's terminal window restricts where the base may end (else there is no goal
    region to shade: a facing-only or gripper-only set holds anywhere the base can turn or reach)."""
    return any(c.window == "terminal" and c.parent == "base" and c.relation in BASE_POSITION_RELATIONS
               for c in constraints)


def judged_world(world: WorldModel, trajectory: dict | None) -> WorldModel:
    """The world as the judge saw it at the motion's end: every recorded object at its last pose
    (terminal constraints are judged there, so a moving target's goal region is drawn there)."""
    from dataclasses import replace

    poses = (trajectory or {}).get("objects") or {}
    return replace(world, objects=tuple(replace(o, pose=tuple(poses[o.name][-1])) if poses.get(o.name) else o
                                        for o in world.objects))


def plot_run(scene, constraints: Sequence[Constraint], trajectory: dict | None, out: str | Path,
             *, title: str | None = None, extra_paths: dict[str, dict] | None = None) -> Path:
    """Draw the scene from above with the goal region and the path(s); write a PNG (or PDF, SVG)
    atomically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 6.4), dpi=110)
    draw_run(ax, scene, constraints, trajectory, title=title, extra_paths=extra_paths)
    out = Path(out)
    fmt = out.suffix.lower().lstrip(".") or "png"
    try:
        # bbox_inches="tight": the wrapped title and the legend below the axes are kept whole
        atomic_write(out, lambda f: fig.savefig(f, format=fmt, bbox_inches="tight"))  # never half a PNG
    finally:
        plt.close(fig)
    return out


def robot_start_and_frame(ax, world: WorldModel, xs, ys):
    """The robot's start (square and heading arrow) and the axes' extent, aspect and labels; the
    start's legend handle."""
    rx, ry, ryaw = world.robot_pose
    handle = ax.plot(rx, ry, "ks", ms=8, label="robot start")[0]
    ax.arrow(rx, ry, 0.35 * math.cos(ryaw), 0.35 * math.sin(ryaw), width=0.02, color="black")
    ax.set_xlim(xs[0], xs[-1])
    ax.set_ylim(ys[0], ys[-1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return handle


def draw_run(ax, scene, constraints: Sequence[Constraint], trajectory: dict | None, *, title: str | None = None,
             extra_paths: dict[str, dict] | None = None) -> None:
    """The top-down picture on matplotlib axes AX: the goal region (terminal base constraints,
    with objects where the motion ended) green, the inadmissible region of the path constraints
    grey, objects at the start, moving objects' tracks and end outlines dashed, the paths. The
    title (TITLE, then a line saying what the shading shows, grey only when some is visible)
    is wrapped; the legend sits below the axes."""
    from matplotlib.patches import Polygon

    from drake_dcg.lexicon import load_lexicon

    world = WorldModel.from_scene(scene) if not isinstance(scene, WorldModel) else scene
    end = judged_world(world, trajectory)
    lex = load_lexicon()
    x0, x1, y0, y1 = world.workspace
    pts_xy = [o.pose[:2] for o in world.objects] + [o.pose[:2] for o in end.objects] + [world.robot_pose[:2]]
    if trajectory:
        pts_xy += [b[:2] for b in trajectory.get("base", [])]
    arr = np.array(pts_xy)
    lo = np.maximum(arr.min(axis=0) - 1.5, [x0, y0])
    hi = np.minimum(arr.max(axis=0) + 1.5, [x1, y1])
    xs = np.linspace(lo[0], hi[0], 300)
    ys = np.linspace(lo[1], hi[1], 300)
    extent = (xs[0], xs[-1], ys[0], ys[-1])
    admissible = base_region_mask(world, constraints, "path", xs, ys)
    ax.imshow(np.where(admissible, 0.0, 1.0), extent=extent, origin="lower", cmap="Greys", alpha=0.25, vmin=0, vmax=1)
    grey = bool((~admissible & ~footprints_mask(world, xs, ys)).any())  # visible beside the objects drawn over it
    if grey:
        ax.plot([], [], "s", color="#bdbdbd", label="where the path may not go")
    goal = np.zeros_like(admissible)
    if has_base_goal(constraints):
        goal = base_region_mask(end, constraints, "terminal", xs, ys) & admissible
        if goal.any():
            ax.contourf(xs, ys, goal.astype(float), levels=[0.5, 1.5], colors=["#4caf50"], alpha=0.35)
            ax.plot([], [], "s", color="#4caf50", alpha=0.5, label="goal region (where the motion was judged)")
    draw_once_regions(ax, world, constraints, xs, ys)
    for o in world.objects:
        rgba = lex.colors.get(o.color or "", (0.6, 0.6, 0.6, 1.0))
        ax.add_patch(Polygon(geometry.rect_corners(o.pose, o.size), closed=True, facecolor=rgba[:3],
                             edgecolor="black", lw=1.0))
        top = geometry.rect_corners(o.pose, o.size)[:, 1].max()
        ax.annotate(o.name, (o.pose[0], top), xytext=(0, 3), textcoords="offset points", ha="center",
                    va="bottom", fontsize=8)
    paths = dict(extra_paths or {})
    if trajectory:
        paths = {"robot": trajectory, **paths}
    labelled_end = False
    for label, traj in paths.items():
        base = np.array(traj.get("base", []))
        if len(base):
            line, = ax.plot(base[:, 0], base[:, 1], "-", lw=2, label=f"{label} base path")
            ax.plot(base[-1, 0], base[-1, 1], "o", color=line.get_color())
            yaw = base[-1, 2]
            ax.arrow(base[-1, 0], base[-1, 1], 0.35 * math.cos(yaw), 0.35 * math.sin(yaw), width=0.02,
                     color=line.get_color())
        for name, poses in (traj.get("objects") or {}).items():
            p = np.array(poses)
            if len(p) and np.linalg.norm(p[-1, :2] - p[0, :2]) > 0.05:
                ax.plot(p[:, 0], p[:, 1], "--", color="grey", lw=1)
                ax.add_patch(Polygon(geometry.rect_corners(p[-1], world.object(name).size), closed=True,
                                     fill=False, edgecolor="grey", ls="--",
                                     label=None if labelled_end else "moving objects at the end"))
                labelled_end = True
    robot_start_and_frame(ax, world, xs, ys)
    if not has_base_goal(constraints):
        shading = "no goal region: the set does not say where the base ends"
    elif goal.any():
        shading = "goal region green"
    else:
        shading = "no goal region: no place satisfies the terminal constraints"
    shading += ", where the path may not go grey" if grey else ""
    from drake_dcg.viz_carry import draw_carried  # SPEC 9.8: carried objects and where they were put

    draw_carried(ax, world, trajectory)
    set_title(ax, shading if title is None else f"{title}\n{shading}")
    legend_below(ax)


def set_title(ax, title: str, width: int = 72) -> None:
    """A title wrapped to the figure's width (a long instruction is not clipped)."""
    import textwrap

    ax.set_title("\n".join(textwrap.fill(line, width) for line in title.splitlines()), fontsize=9)


def legend_below(ax, handles=None) -> None:
    """The legend under the axes, where it hides no object's label (saved with bbox_inches="tight")."""
    kwargs = {"handles": handles} if handles is not None else {}
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=7, frameon=False, **kwargs)


def footprints_mask(world: WorldModel, xs, ys) -> np.ndarray:
    """Grid cells (ys x xs) inside some object's footprint."""
    from matplotlib.path import Path as Outline

    X, Y = np.meshgrid(xs, ys)
    points = np.column_stack([X.ravel(), Y.ravel()])
    inside = np.zeros(len(points), bool)
    for o in world.objects:
        inside |= Outline(geometry.rect_corners(o.pose, o.size)).contains_points(points)
    return inside.reshape(X.shape)


def draw_once_regions(ax, world: WorldModel, constraints: Sequence[Constraint], xs, ys, colour: str = ONCE_COLOUR,
                      label: str = "passes through (once on the way)") -> bool:
    """Hatch where the once relations (SPEC 9.3: between X and Y, past X on a side, via X) hold, each
    with its objects at the start; False when the set has none."""
    once = [c for c in constraints if c.window == "once" and c.parent == "base" and c.relation in BASE_POSITION_RELATIONS]
    if not once:
        return False
    mask = base_region_mask(world, once, "once", xs, ys)
    if not mask.any():
        return False
    ax.contourf(xs, ys, mask.astype(float), levels=[0.5, 1.5], colors=[colour], alpha=0.25, hatches=["\\\\"])
    ax.contour(xs, ys, mask.astype(float), levels=[0.5], colors=[colour], linewidths=1.0)
    ax.plot([], [], "s", color=colour, alpha=0.5, label=label)
    return True


REPLAY_FOV_DEG = 75.0  # Meshcat's default perspective camera's vertical field of view
TILT = 0.15  # horizontal offset of the camera per metre of height: +y points up the screen


def scene_extent(world: WorldModel, margin: float = 1.0) -> tuple[float, float, float, float]:
    """(x min, x max, y min, y max) around the robot and every object, `margin` m beyond them."""
    pts = [world.robot_pose[:2]]
    for o in world.objects:
        pts += [tuple(c) for c in geometry.rect_corners(o.pose, o.size)]
    arr = np.array(pts, dtype=float)
    (x0, y0), (x1, y1) = arr.min(axis=0) - margin, arr.max(axis=0) + margin
    return float(x0), float(x1), float(y0), float(y1)


def top_down_camera(world: WorldModel) -> tuple[np.ndarray, np.ndarray]:
    """(camera position, target) that look down on the whole scene from above.

    The camera sits over the scene's centre high enough for the larger side to fit
    the field of view, tipped a little towards -y so +y points up the screen (a
    camera exactly overhead has no "up").
    """
    x0, x1, y0, y1 = scene_extent(world)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    half_diagonal = math.hypot(x1 - x0, y1 - y0) / 2
    tilt = math.atan(TILT)  # the view leans this far from the vertical; the scene must fit what is left
    height = max(2.0, half_diagonal / math.tan(math.radians(REPLAY_FOV_DEG) / 2 - tilt))
    return np.array([cx, cy - TILT * height, height]), np.array([cx, cy, 0.0])


REPLAY_ELEVATION_DEG = 50.0  # how steeply the replay camera looks down on the robot and its goal
ROBOT_HEIGHT_M = 1.0  # the camera aims this far above the floor: at the robot, not at its wheels


def goal_points(world: WorldModel, constraints: Sequence[Constraint], cell: float = 0.1) -> np.ndarray:
    """Points (n x 2) a replay must show: the goal region's cells for each stage (the corners of
    the objects the set names where it has none), the robot's start always."""
    from drake_dcg.regions import stage_sets

    x0, x1, y0, y1 = world.workspace
    xs, ys = np.arange(x0 + cell / 2, x1, cell), np.arange(y0 + cell / 2, y1, cell)
    pts = [np.array([world.robot_pose[:2]], float)]
    named = {c.child for c in constraints if c.child in world.names and not c.is_implicit_collision}
    for _, cs in stage_sets(list(constraints)):
        if has_base_goal(cs):
            mask = base_region_mask(world, cs, "terminal", xs, ys) & base_region_mask(world, cs, "path", xs, ys)
            iy, ix = np.nonzero(mask)
            if len(ix):
                pts.append(np.column_stack([xs[ix], ys[iy]]))
                continue
        for name in {c.child for c in cs} & named:
            o = world.object(name)
            pts.append(np.asarray(geometry.rect_corners(o.pose, o.size), float))
    return np.vstack(pts)


def replay_camera(world: WorldModel, constraints: Sequence[Constraint] = (),
                  others: Sequence[Sequence[Constraint]] = ()) -> tuple[np.ndarray, np.ndarray]:
    """(camera position, target) of a replay that frames the robot and its goal: from behind the
    robot's start, REPLAY_ELEVATION_DEG above the floor, close enough that the robot is large and
    the goal (every stage's region, or the objects the set names; also those of the `others`
    alternatives) is in view. Without a goal the view takes in the whole scene, from that angle."""
    pts = np.vstack([goal_points(world, cs) for cs in (constraints, *others) if cs] or [np.zeros((0, 2))])
    if len(pts) < 2:
        x0, x1, y0, y1 = scene_extent(world)
        pts = np.array([[x0, y0], [x1, y1]])
    lo, hi = pts.min(axis=0) - 0.6, pts.max(axis=0) + 0.6  # the robot's half footprint beyond every point
    centre = (lo + hi) / 2
    radius = max(1.5, float(np.linalg.norm(hi - lo)) / 2)
    start = np.asarray(world.robot_pose[:2], float)
    away = start - centre
    if np.linalg.norm(away) < 0.3:  # the goal is around the robot: look from behind its heading
        yaw = world.robot_pose[2]
        away = -np.array([math.cos(yaw), math.sin(yaw)])
    away /= np.linalg.norm(away)
    distance = radius / math.sin(math.radians(REPLAY_FOV_DEG) / 2) * 1.1
    elevation = math.radians(REPLAY_ELEVATION_DEG)
    camera = np.array([*(centre + away * distance * math.cos(elevation)), distance * math.sin(elevation)])
    return camera, np.array([centre[0], centre[1], ROBOT_HEIGHT_M / 2])


def frame_scene(meshcat, world: WorldModel, constraints: Sequence[Constraint] = (),
                others: Sequence[Sequence[Constraint]] = ()) -> None:
    """Point a Meshcat replay's opening camera at the robot and its goal (replay_camera); with no
    constraints, down at the whole scene. Meshcat's grid is hidden: it lies in the plane of the
    scene's floor, and the two drawn in one plane show as stripes across the floor (seen in
    headless Chromium, issue 23)."""
    camera, target = replay_camera(world, constraints, others) if constraints else top_down_camera(world)
    meshcat.SetCameraPose(camera, target)
    meshcat.SetProperty("/Grid", "visible", False)


def new_meshcat():
    """A Meshcat server for a replay, without Drake's "Meshcat listening for connections" INFO
    line (noise in a script's output; the replay is saved as HTML anyway)."""
    import logging

    from pydrake.geometry import Meshcat

    logger = logging.getLogger("drake")
    level = logger.level
    logger.setLevel(logging.WARNING)
    try:
        return Meshcat()
    finally:
        logger.setLevel(level)


STAGE_COLOURS = ("#4caf50", "#2196f3", "#ff9800", "#9c27b0", "#e91e63", "#795548")


def plot_stages(scene, constraints: Sequence[Constraint], trajectory: dict | None, out: str | Path, *,
                title: str | None = None, others: Sequence[Sequence[Constraint]] = ()) -> Path:
    """A staged set (SPEC 8.2) and/or alternatives (8.3) from above: each stage's goal region in
    its own colour, numbered by stage, with the objects where they were at that stage's end
    (`trajectory["stage_ends"]`); the executed set's path bold, the goal regions of the other
    alternatives (`others`) faint and hatched; stage ends marked on the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch, Polygon

    from drake_dcg.lexicon import load_lexicon
    from drake_dcg.regions import stage_sets

    world = WorldModel.from_scene(scene) if not isinstance(scene, WorldModel) else scene
    lex = load_lexicon()
    traj = trajectory or {}
    t = np.asarray(traj.get("t", []), float)
    base = np.asarray(traj.get("base", []), float)
    ends = list(traj.get("stage_ends") or ([float(t[-1])] if len(t) else []))
    x0, x1, y0, y1 = world.workspace
    pts = np.array([o.pose[:2] for o in world.objects] + [world.robot_pose[:2]] + [b[:2] for b in base])
    lo, hi = np.maximum(pts.min(axis=0) - 1.5, [x0, y0]), np.minimum(pts.max(axis=0) + 1.5, [x1, y1])
    xs, ys = np.linspace(lo[0], hi[0], 300), np.linspace(lo[1], hi[1], 300)

    def world_at(k):
        """The objects where the trajectory had them at the end of stage k (as judged)."""
        if not ends or not len(t) or not traj.get("objects"):
            return world
        i = int(np.argmin(np.abs(t - ends[min(k, len(ends)) - 1])))
        from dataclasses import replace
        return replace(world, objects=tuple(replace(o, pose=tuple(traj["objects"][o.name][i]))
                                            if o.name in traj["objects"] else o for o in world.objects))

    def region(w, cs):
        return base_region_mask(w, cs, "terminal", xs, ys) & base_region_mask(w, cs, "path", xs, ys)

    fig, ax = plt.subplots(figsize=(6.4, 6.4), dpi=110)
    handles = []
    for alt in others:
        for k, cs in stage_sets(alt):
            if any(c.parent == "base" and c.window == "terminal" and c.relation != "orientation" for c in cs):
                ax.contourf(xs, ys, region(world_at(k or 1), cs).astype(float), levels=[0.5, 1.5],
                            colors=["#9e9e9e"], alpha=0.15, hatches=["//"])
    if others:
        handles.append(Patch(facecolor="#9e9e9e", alpha=0.3, hatch="//", label="other alternatives"))
    for k, cs in stage_sets(constraints):
        colour = STAGE_COLOURS[((k or 1) - 1) % len(STAGE_COLOURS)]
        if not any(c.parent == "base" and c.window == "terminal" and c.relation != "orientation" for c in cs):
            continue  # a facing or gripper stage constrains no base position: nothing to shade
        mask = region(world_at(k or 1), cs)
        if not mask.any():
            continue
        ax.contourf(xs, ys, mask.astype(float), levels=[0.5, 1.5], colors=[colour], alpha=0.35)
        iy, ix = np.nonzero(mask)
        ax.annotate(str(k or 1), (xs[ix].mean(), ys[iy].mean()), ha="center", va="center", fontsize=11,
                    fontweight="bold", color="white", bbox=dict(boxstyle="circle", fc=colour, ec="none"))
        label = f"stage {k} goal" if k else ("executed alternative's goal" if others else "goal")
        handles.append(Patch(facecolor=colour, alpha=0.5, label=label))
    for k, cs in stage_sets(constraints):  # SPEC 9.3: where each stage passes through, hatched in its colour
        colour = STAGE_COLOURS[((k or 1) - 1) % len(STAGE_COLOURS)]
        if draw_once_regions(ax, world_at(max((k or 1) - 1, 1)), cs, xs, ys, colour=colour,
                             label=f"stage {k or 1} passes through"):
            handles.append(Patch(facecolor=colour, alpha=0.25, hatch="\\\\", label=f"stage {k or 1} passes through"))
    for o in world.objects:
        rgba = lex.colors.get(o.color or "", (0.6, 0.6, 0.6, 1.0))
        ax.add_patch(Polygon(geometry.rect_corners(o.pose, o.size), closed=True, facecolor=rgba[:3],
                             edgecolor="black", lw=1.0))
        ax.annotate(o.name, (o.pose[0], geometry.rect_corners(o.pose, o.size)[:, 1].max()), xytext=(0, 3),
                    textcoords="offset points", ha="center", va="bottom", fontsize=8)
        poses = np.asarray((traj.get("objects") or {}).get(o.name, []), float)
        if len(poses) and np.linalg.norm(poses[-1, :2] - poses[0, :2]) > 0.05:
            ax.plot(poses[:, 0], poses[:, 1], "--", color="grey", lw=1)
            ax.add_patch(Polygon(geometry.rect_corners(poses[-1], o.size), closed=True, fill=False,
                                 edgecolor=rgba[:3], ls="--", lw=1.5))
    if len(base):
        line, = ax.plot(base[:, 0], base[:, 1], "-", color="black", lw=2, label="robot base path")
        handles.append(line)
        for k, end in enumerate(ends, 1):
            i = int(np.argmin(np.abs(t - end)))
            ax.plot(base[i, 0], base[i, 1], "o", color=STAGE_COLOURS[(k - 1) % len(STAGE_COLOURS)], ms=7,
                    markeredgecolor="black")
    handles.append(robot_start_and_frame(ax, world, xs, ys))
    from drake_dcg.viz_carry import draw_carried  # SPEC 9.8: carried objects and where they were put

    handles += draw_carried(ax, world, traj)
    set_title(ax, title or "goal regions by stage")
    legend_below(ax, handles)
    out = Path(out)
    fmt = out.suffix.lower().lstrip(".") or "png"
    try:
        atomic_write(out, lambda f: fig.savefig(f, format=fmt, bbox_inches="tight"))
    finally:
        plt.close(fig)
    return out
