"""Pictures of a pick-and-place (SPEC 9.8) from a run's record: where each carried object went and
the surface it ended on, drawn onto the top-down plots of viz.py."""
from __future__ import annotations

import numpy as np

CARRIED_M = 0.05  # an object whose box centre moved farther than this was carried (or knocked)


def carried_objects(trajectory: dict | None) -> dict[str, np.ndarray]:
    """name -> its recorded [x, y, z, roll, pitch, yaw] samples, for the objects that moved."""
    out = {}
    for name, poses in ((trajectory or {}).get("objects_3d") or {}).items():
        p = np.asarray(poses, float)
        if len(p) and np.max(np.linalg.norm(p[:, :3] - p[0, :3], axis=1)) > CARRIED_M:
            out[name] = p
    return out


def end_surface(world, name: str, poses: np.ndarray, trajectory: dict) -> str:
    """What the object stands on at the end: the surface whose recorded top its bottom touches, else the floor."""
    from drake_dcg.manipulation_judge import bottom, top

    size = world.object(name).size
    b = bottom(poses[-1], size)
    tracks = (trajectory.get("objects_3d") or {})
    for o in world.objects:
        if o.name == name or o.type not in ("table", "shelf", "box", "block") or o.name not in tracks:
            continue
        q = np.asarray(tracks[o.name][-1], float)
        if abs(top(q, o.size) - b) <= 0.015 and _inside(poses[-1][:2], q, o.size):
            return o.name
    return "floor"


def _inside(xy, pose3, size) -> bool:
    from drake_dcg import geometry

    yaw = float(pose3[5])
    return float(geometry.rect_distance(np.asarray(xy, float), (pose3[0], pose3[1], yaw), size[:2])) <= 1e-6


def draw_carried(ax, world, trajectory: dict | None) -> list:
    """Each carried object's path (solid, its colour), where it ended and the surface it was put on
    (outlined, named); returns legend handles."""
    from matplotlib.patches import Polygon

    from drake_dcg import geometry
    from drake_dcg.lexicon import load_lexicon

    lex = load_lexicon()
    handles = []
    for name, p in carried_objects(trajectory).items():
        o = world.object(name)
        rgba = lex.colors.get(o.color or "", (0.3, 0.3, 0.3, 1.0))
        surface = end_surface(world, name, p, trajectory)
        line, = ax.plot(p[:, 0], p[:, 1], "-", color=rgba[:3], lw=2.5, alpha=0.9, marker="",
                        label=f"{name} carried (o start, * end, put on {surface})")
        ax.plot(p[0, 0], p[0, 1], "o", color=rgba[:3], ms=6, markeredgecolor="black")
        if surface != "floor":
            s = np.asarray(trajectory["objects_3d"][surface][-1], float)
            ax.add_patch(Polygon(geometry.rect_corners((s[0], s[1], s[5]), world.object(surface).size), closed=True,
                                 fill=False, edgecolor=rgba[:3], lw=3))
        ax.plot(p[-1, 0], p[-1, 1], "*", color=rgba[:3], ms=14, markeredgecolor="black")
        ax.annotate(f"{name} put on {surface}", (p[-1, 0], p[-1, 1]), xytext=(6, -12), textcoords="offset points",
                    fontsize=8, color="black")
        handles.append(line)
    return handles
