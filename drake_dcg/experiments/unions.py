"""Unions (issue 10, SPEC 8.3): grounding k alternatives with DCG against searching G3's power set.

The paper's first limitation is that all constraints must intersect; a union
of k outcomes ("go to a box" with k boxes) asks a model to return a set of
sets. Here DCG grounds it as drake_dcg.inference.alternatives does: one
referent query ("the box": which objects fit) and one single-goal inference
per alternative, so the cost grows linearly in k. G3 grounds a verb phrase by
scoring whole candidate constraint sets, one per subset of the space's
candidates; to return any union of the k proximity goals it must search that
power set (2^k sets, each with its candidate trajectory). We time G3 on the
same scene and symbol space (proximity to each of the k boxes) grounding
"go to the green box", which searches exactly that power set once.

Scene k: k boxes on a grid, the first green, the others of other colours.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from drake_dcg.experiments.common import (corpus_path, model_available, pyplot, table, timed,
                                          timed_fresh_candidates, write_report)
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint, canonical, with_implicit_constraints
from drake_dcg.world import WorldModel

INSTRUCTION = "go to a box"
G3_INSTRUCTION = "go to the green box"
COLOURS = ("red", "blue", "yellow", "orange", "purple", "white", "black")
G3_CANDIDATES_MAX_K = 8  # building 2^k candidate trajectories beyond this takes minutes


def scene_for(k: int):
    objs = []
    for i in range(k):
        colour = "green" if i == 0 else COLOURS[(i - 1) % len(COLOURS)]
        x, y = 1.5 + 1.5 * (i % 4), -2.25 + 1.5 * (i // 4)
        objs.append({"name": f"box_{i + 1:02d}", "type": "box", "color": colour, "pose": [x, y, 0.0]})
    return parse_scene({"robot": "mobile_manipulator", "robot_pose": [-2.0, 0.0, 0.0],
                        "workspace": [-8.0, 10.0, -8.0, 8.0], "objects": objs}, f"unions (k = {k})")


def _space(world: WorldModel):
    from drake_dcg.inference.space import SpaceConfig, SymbolSpace

    return SymbolSpace.from_world(world, SpaceConfig(relation_parents=(("proximity", ("base",)),),
                                                     windows=("terminal",)))


def _power_set_candidates(world: WorldModel):
    """G3's candidates for the unions space: one end pose per subset of the k proximity goals."""
    from drake_dcg.experiments.runtime import subset_candidates

    return subset_candidates(world, _space(world))


def _dcg_row(model, k: int, repeats: int) -> dict[str, Any]:
    from drake_dcg.inference.alternatives import ground_instruction

    world = WorldModel.from_scene(scene_for(k))
    ms, g = timed(lambda: ground_instruction(model, INSTRUCTION, world).answered(), repeats)
    expected = {canonical(with_implicit_constraints([Constraint("proximity", "base", b)], world.names))
                for b in world.names}
    return {"ms": ms, "inference_ms": g.inference_ms, "alternatives": len(g.alternative_sets),
            "inferences": 1 + k if k > 1 else 1, "correct": set(g.alternative_sets) == expected}


def _g3_row(g3, k: int, repeats: int) -> dict[str, Any]:
    from drake_dcg.language.parser import parse_scored

    world = WorldModel.from_scene(scene_for(k))
    space = _space(world)
    parses = parse_scored(G3_INSTRUCTION, k=1)
    g3.__dict__.pop("_scene_cache", None)
    g3.__dict__.pop("_traj_cache", None)
    g3.trajectory_candidates = _power_set_candidates
    out: dict[str, Any] = {"candidates": 2 ** k}
    out["scoring_ms"], g = timed(lambda: g3.ground(G3_INSTRUCTION, world, parses=parses, space=space), repeats)
    out["correct"] = {c.child for c in g.explicit} == {"box_01"}

    out["with_candidates_ms"] = timed_fresh_candidates(g3, G3_INSTRUCTION, world, parses, space,
                                                       max(1, min(repeats, 2)))
    return out


def run(out_dir: Path, *, quick: bool = False) -> Path:
    from drake_dcg.inference import load_model
    from drake_dcg.resources import default_model_dir

    out_dir = Path(out_dir)
    ks = list(range(1, 7 if quick else 17))
    repeats = 3 if quick else 5
    g3_max = 6 if quick else G3_CANDIDATES_MAX_K
    model = load_model(default_model_dir())
    data: dict[str, Any] = {"k": ks, "dcg": {}, "g3": {}, "quick": quick, "instruction": INSTRUCTION,
                            "g3_instruction": G3_INSTRUCTION}
    for k in ks:
        data["dcg"][k] = _dcg_row(model, k, repeats)
    why = model_available("g3")
    if why is None:
        try:
            from drake_dcg.corpus.training import train

            g3 = train(corpus_path("A", out_dir), None, kind="g3", held_out=False)
            for k in ks:
                if k > g3_max:
                    break
                data["g3"][k] = _g3_row(g3, k, repeats)
        except Exception as e:  # the table says what failed
            data["g3_error"] = f"{type(e).__name__}: {e}"
    else:
        data["g3_error"] = why
    _plot(data, out_dir / "unions.png")
    rows = []
    for k in ks:
        d, g = data["dcg"][k], data["g3"].get(k)
        rows.append([k, d["alternatives"], "yes" if d["correct"] else "no", d["inferences"], f"{d['ms']:.1f}",
                     g["candidates"] if g else 2 ** k, f"{g['scoring_ms']:.1f}" if g else "-",
                     f"{g['with_candidates_ms']:.0f}" if g else "-"])
    t = table(["k", "alternatives", "exact", "DCG inferences", "DCG parse + ground [ms]", "G3 candidate sets",
               "G3 scoring [ms]", "G3 with candidates [ms]"], rows)
    all_ok = all(d["correct"] for d in data["dcg"].values())
    note = f"\n\nG3 not run: {data['g3_error']}" if "g3_error" in data else ""
    body = f""""{INSTRUCTION}" in scenes of k = 1..{ks[-1]} boxes, grounded by the shipped default model through
drake_dcg.inference.alternatives (median of {repeats} runs, 2-core machine shared with other work). Every
box is an alternative (SPEC 8.3); the alternatives were {'all exact' if all_ok else 'NOT all exact'}. DCG
needs one referent query and one single-goal inference per alternative: its cost is linear in k. G3
(trained on corpus A) grounds "{G3_INSTRUCTION}" in the same symbol space (proximity to each box), which
searches the 2^k candidate sets once: the least it must do to return a union of the k goals.
"with candidates" builds the 2^k end poses as G3 must for a new scene (k <= {g3_max} measured: beyond it
the build takes minutes).

{t}{note}

Which alternative is executed (the shortest planned) is measured by the planning work (`run` plans every
alternative); this experiment measures grounding only.

![unions](unions.png)
"""
    return write_report(out_dir, "unions", "Unions: k alternatives with DCG against G3's power set", body, data)


def _plot(data: dict[str, Any], path: Path) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.8))
    ks = data["k"]
    ax.plot(ks, [data["dcg"][k]["ms"] for k in ks], "o-", label="DCG, k alternatives")
    for field, label in (("scoring_ms", "G3 scoring 2^k sets"), ("with_candidates_ms", "G3 with its candidates")):
        gk = [k for k in ks if k in data["g3"]]
        if gk:
            ax.plot(gk, [data["g3"][k][field] for k in gk], "s--", label=label)
    ax.set_yscale("log")
    ax.set_xlabel("alternatives k (boxes in the scene)")
    ax.set_ylabel("time [ms]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
