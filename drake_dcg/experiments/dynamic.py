"""Dynamic scenes: "approach the blue box" in three scenes, each with one moving object.

The grounding is the same symbol set in all three; the planner aims at where
a moving object will be. Success: the terminal relation (base within 0.8 m of
the blue box, judged against the box's pose at the final time) holds in the
simulated motion, and nothing is hit.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from drake_dcg.experiments.common import pyplot, table, write_report
from drake_dcg.scene.schema import parse_scene
from drake_dcg.world import WorldModel

INSTRUCTION = "approach the blue box"


def _scene(label: str, objects: list[dict]):
    return parse_scene({"robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "objects": objects},
                       f"dynamic {label}")


def scenes():
    box = lambda name, color, x, y, v=None: {"name": name, "type": "box", "color": color,  # noqa: E731
                                             "size": [0.4, 0.4, 0.4], "pose": [x, y, 0.0],
                                             **({"velocity": v} if v else {})}
    return {
        "target moves sideways": _scene("1", [box("blue_box", "blue", 3.0, -1.0, [0.0, 0.35]),
                                              box("red_box", "red", -1.5, 2.0), box("green_box", "green", 0.5, -2.6)]),
        "target moves away": _scene("2", [box("blue_box", "blue", 2.2, 1.6, [0.3, 0.0]),
                                          box("red_box", "red", -2.0, -1.0), box("green_box", "green", 1.0, -2.4)]),
        "another object crosses": _scene("3", [box("blue_box", "blue", 3.2, 0.3),
                                               box("red_box", "red", 1.5, 2.4, [0.0, -0.6]),
                                               box("green_box", "green", -1.8, 1.8)]),
    }


def run(out_dir: Path, *, quick: bool = False) -> Path:
    from drake_dcg.execution import run_constraints
    from drake_dcg.inference import load_model
    from drake_dcg.resources import default_model_dir

    out_dir = Path(out_dir)
    model = load_model(default_model_dir())
    data: dict[str, Any] = {"instruction": INSTRUCTION, "scenes": {}}
    runs = {}
    for label, scene in scenes().items():
        world = WorldModel.from_scene(scene)
        g = model.ground(INSTRUCTION, world)
        cons = [c for c, _ in g.constraints]
        outcome = run_constraints(scene, cons, simulate_motion=True)
        js = outcome.to_json()
        runs[label] = (scene, cons, js.get("trajectory"))
        data["scenes"][label] = {"explicit": sorted(c.describe() for c in g.explicit), "exit_code": outcome.exit_code,
                                 "planned": bool(js["plan"]["success"]), "satisfied": outcome.satisfied,
                                 "duration_s": js["plan"].get("duration_s"), "violations": outcome.violations,
                                 "final_distance_m": _final_distance(js.get("trajectory"), scene)}
    _plot(runs, out_dir / "dynamic.png")
    rows = [[label, "; ".join(d["explicit"]), d["planned"], d["satisfied"],
             "-" if d["final_distance_m"] is None else f"{d['final_distance_m']:.2f}", d["duration_s"]]
            for label, d in data["scenes"].items()]
    held = sum(1 for d in data["scenes"].values() if d["satisfied"])
    t = table(["scene", "grounded", "planned", "relation holds (simulated)", "final base-box distance [m]",
               "motion [s]"], rows)
    body = f""""{INSTRUCTION}" in three scenes with one moving object each, grounded by the default model,
planned with prediction of the moving object and simulated (objects glide at their velocity and collide).

{t}

The terminal relation held in **{held} of 3** scenes (paper: all three).

![dynamic](dynamic.png)
"""
    return write_report(out_dir, "dynamic", "Dynamic scenes", body, data)


def _final_distance(traj, scene) -> float | None:
    if not traj or "objects" not in traj or "blue_box" not in traj["objects"]:
        return None
    from drake_dcg import geometry

    o = scene.object("blue_box")
    pose = traj["objects"]["blue_box"][-1]
    return float(geometry.rect_distance(traj["base"][-1][:2], pose, o.size))


def _plot(runs, out: Path) -> None:
    plt = pyplot()
    from matplotlib.patches import Polygon

    from drake_dcg.geometry import rect_corners

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.4))
    colors = {"blue": "tab:blue", "red": "tab:red", "green": "tab:green"}
    for ax, (label, (scene, _, traj)) in zip(axes, runs.items()):
        for o in scene.objects:
            c = colors.get(o.color, "0.5")
            ax.add_patch(Polygon(rect_corners(o.pose, o.size), closed=True, color=c, alpha=0.35))
            if traj and o.name in traj.get("objects", {}):
                p = traj["objects"][o.name]
                ax.add_patch(Polygon(rect_corners(p[-1], o.size), closed=True, color=c, alpha=0.9))
                if o.moving:
                    ax.plot([q[0] for q in p], [q[1] for q in p], ":", color=c)
        if traj:
            ax.plot([b[0] for b in traj["base"]], [b[1] for b in traj["base"]], "k-", label="base path")
        ax.plot([scene.robot_pose[0]], [scene.robot_pose[1]], "k^")
        ax.set_aspect("equal")
        ax.set_xlim(-3, 5)
        ax.set_ylim(-3.5, 3.5)
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="lower left")
    fig.suptitle('"approach the blue box": faint = start, solid = end, dotted = object motion', fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
