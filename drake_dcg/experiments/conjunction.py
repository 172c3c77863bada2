"""Conjunction in a cluttered world: "move near the red box and the blue crate" among 50 objects.

The scene is sampled (seeded) with 48 objects of other types, plus a red box
and a blue crate placed near each other, so the referring expressions stay
unambiguous; the shipped default model grounds it. The paper reports about
25 ms of inference in a 50-object world.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from drake_dcg.experiments.common import pyplot, table, timed, write_report
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint, canonical, with_implicit_constraints
from drake_dcg.world import WorldModel

INSTRUCTION = "move near the red box and the blue crate"
PAPER_MS = 25.0
N_OBJECTS = 50
WORKSPACE = (-10.0, 10.0, -10.0, 10.0)


def cluttered_scene(seed: int = 7, n_objects: int = N_OBJECTS):
    from drake_dcg.scene.sampler import earlier_types, sample_scene

    types = [t for t in earlier_types() if t != "box"]  # the scene of rounds 1-2 (no schema-3 types)
    others = sample_scene(seed, n_objects - 2, robot="mobile_manipulator", types=types, workspace=WORKSPACE,
                          robot_pose=(0.0, 0.0, 0.0), gap=0.3)
    objs = [o.to_dict() for o in others.objects]
    # The two boxes go where the sampler left room, 1.2 m apart (a base pose near both exists).
    from drake_dcg.geometry import rects_overlap

    for x in [i * 0.5 for i in range(-16, 17)]:
        for y in [j * 0.5 for j in range(-16, 17)]:
            a = {"name": "red_box", "type": "box", "color": "red", "size": [0.4, 0.4, 0.4], "pose": [x, y, 0.0]}
            b = {"name": "blue_crate", "type": "box", "color": "blue", "size": [0.6, 0.5, 0.5],
                 "pose": [x, y - 1.2, 0.0]}
            if abs(x) < 1.5 and abs(y) < 2.5:
                continue
            clash = any(rects_overlap(n["pose"], n["size"], o["pose"], o["size"], margin=0.5)
                        for n in (a, b) for o in objs)
            if not clash:
                data = {"robot": "mobile_manipulator", "robot_pose": [0, 0, 0], "workspace": list(WORKSPACE),
                        "objects": objs + [a, b]}
                return parse_scene(data, "conjunction (50 objects)")
    raise RuntimeError("no room for the two boxes")  # pragma: no cover - seeded scene has room


def run(out_dir: Path, *, quick: bool = False) -> Path:
    from drake_dcg.inference import load_model
    from drake_dcg.resources import default_model_dir

    out_dir = Path(out_dir)
    scene = cluttered_scene()
    world = WorldModel.from_scene(scene)
    model = load_model(default_model_dir())
    ms, g = timed(lambda: model.ground(INSTRUCTION, world), 3 if quick else 7)
    inf = [model.ground(INSTRUCTION, world).inference_ms for _ in range(3 if quick else 7)]
    inf.sort()
    expected = with_implicit_constraints([Constraint("proximity", "base", "red_box"),
                                          Constraint("proximity", "base", "blue_crate")], world.names)
    correct = canonical(g.constraint_set) == canonical(expected)
    data: dict[str, Any] = {"instruction": INSTRUCTION, "n_objects": len(world.objects),
                            "inference_ms_median": inf[len(inf) // 2], "ground_ms_median": ms,
                            "parse_ms": g.parse_ms, "correct": correct,
                            "explicit": sorted(c.describe() for c in g.explicit),
                            "n_constraints": len(g.constraints),
                            "evaluations": sum(p.factor_evaluations for p in g.phrases)}
    _plot(world, g, out_dir / "conjunction.png")
    t = table(["", "ours", "paper"], [
        ["objects in the world", len(world.objects), 50],
        ["inference time [ms]", f"{data['inference_ms_median']:.1f}", f"~{PAPER_MS:.0f}"],
        ["parse + inference [ms]", f"{ms:.1f}", "-"],
        ["factor evaluations", data["evaluations"], "-"],
        ["inferred set correct", "yes" if correct else "no", "yes"],
    ])
    body = f""""{INSTRUCTION}" in a seeded 50-object world (48 sampled objects of other types, the red box and
the blue crate), grounded by the shipped default model (DCG trained on corpus B). Median of repeated runs.

{t}

Inferred explicit constraints: {', '.join(data['explicit'])}; plus {len(g.constraints) - len(data['explicit'])}
implicit collision constraints (one per object).

![conjunction](conjunction.png)
"""
    return write_report(out_dir, "conjunction", "Conjunction in a 50-object world", body, data)


def _plot(world: WorldModel, g, out: Path) -> None:
    plt = pyplot()
    from matplotlib.patches import Polygon

    from drake_dcg.geometry import rect_corners

    targets = {c.child for c in g.explicit}
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    for o in world.objects:
        color = "tab:red" if o.name == "red_box" else "tab:blue" if o.name == "blue_crate" else "0.7"
        ax.add_patch(Polygon(rect_corners(o.pose, o.size), closed=True, color=color,
                             alpha=0.9 if o.name in targets else 0.5))
    ax.plot([world.robot_pose[0]], [world.robot_pose[1]], "k^", label="robot")
    ax.set_xlim(WORKSPACE[0], WORKSPACE[1])
    ax.set_ylim(WORKSPACE[2], WORKSPACE[3])
    ax.set_aspect("equal")
    ax.set_title("50 objects; grounded targets coloured")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
