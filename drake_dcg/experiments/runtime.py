"""Runtime (paper Figs 5-6): inference time against the number of constraints n.

The symbol space holds n constraint variables: proximity, x-half-plane and
y-half-plane between the base and a green box (n = 1..3), then the same for a
blue box (n = 4..6), continued with a red and a yellow box to n = 12. DCG
evaluates its ternary factors per variable (3n values); G3 searches the 2^n
sets of active constraints. Both models are trained on corpus A; the
instruction is "go to the green box"; the parse is given (inference only).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from drake_dcg.corpus.training import train
from drake_dcg.experiments.common import (corpus_path, model_available, pyplot, table, timed,
                                          timed_fresh_candidates, write_report)
from drake_dcg.scene.schema import parse_scene
from drake_dcg.world import WorldModel

INSTRUCTION = "go to the green box"
BOXES = (("green_box", "green", (2.0, 1.0)), ("blue_box", "blue", (2.0, -1.0)),
         ("red_box", "red", (-1.5, 2.0)), ("yellow_box", "yellow", (-1.5, -2.0)))
RELATIONS = ("proximity", "half_plane_x", "half_plane_y")
PAPER_SAVED_AT_6 = 0.88


def scene_for(n: int):
    k = math.ceil(n / 3)
    objs = [{"name": nm, "type": "box", "color": c, "pose": [x, y, 0.0]} for nm, c, (x, y) in BOXES[:k]]
    return parse_scene({"robot": "mobile_manipulator", "robot_pose": [0, 0, 0], "objects": objs}, "runtime")


def _subset_space_class():
    from drake_dcg.inference.space import SymbolSpace

    class SubsetSpace(SymbolSpace):
        """A space holding only some constraint variables: indices refer to its own variable list."""

        def variable_index(self, key):
            return self.variables.index(tuple(key))  # ValueError when not in the space

    return SubsetSpace


def space_for(world: WorldModel, n: int):
    """A SymbolSpace holding exactly the first n (relation, box) variables."""
    from drake_dcg.inference.space import SpaceConfig, SymbolSpace

    SubsetSpace = _subset_space_class()
    cfg = SpaceConfig(relation_parents=tuple((r, ("base",)) for r in RELATIONS), windows=("terminal",))
    full = SymbolSpace.from_world(world, cfg)
    order = []
    for b, _, _ in BOXES:
        for r in RELATIONS:
            if b in world.names:
                order.append(full.variable_index((r, "base", b, "terminal")))
    sel = np.array(order[:n], dtype=int)
    return SubsetSpace(cfg, full.object_names, full.objects, full.regions,
                       tuple(full.variables[i] for i in sel), full.region_rel, full.region_child,
                       full.var_sig[sel], full.var_child[sel])


def subset_candidates(world: WorldModel, space) -> list:
    """G3's trajectories for a space: one per subset of its variables (2^n, as active constraints),
    each ending at the admissible base position nearest the start (or staying put when none exists)."""
    from itertools import combinations

    from drake_dcg.corpus.generator import admissible_base_positions
    from drake_dcg.inference.g3 import CandidateTrajectory
    from drake_dcg.symbols import Constraint

    cons = [Constraint(r, p, c, w, "active") for r, p, c, w in space.variables]
    start = np.array(world.robot_pose[:2])
    out = []
    for k in range(len(cons) + 1):
        for subset in combinations(cons, k):
            pts = admissible_base_positions(world, subset)
            p = pts[np.argmin(np.linalg.norm(pts - start, axis=1))] if len(pts) else start
            target = world.object(subset[0].child).center if subset else start + [1.0, 0.0]
            yaw = float(np.arctan2(target[1] - p[1], target[0] - p[0]))
            out.append(CandidateTrajectory(frozenset(subset), (float(p[0]), float(p[1]), yaw),
                                           (float(p[0]) + 0.3, float(p[1]), 0.9)))
    return out


def power_set_candidates(n: int):
    """G3's candidate builder for the runtime space of n variables (`subset_candidates`)."""
    return lambda world: subset_candidates(world, space_for(world, n))


CANDIDATES_MAX_N = 10  # building 2^n candidates beyond this takes minutes


def _time_model(model, n: int, repeats: int) -> dict[str, Any]:
    from drake_dcg.language.parser import parse_scored

    world = WorldModel.from_scene(scene_for(n))
    space = space_for(world, n)
    parses = parse_scored(INSTRUCTION, k=1)
    # The models cache per-world features keyed by (world, space config); spaces of one config with
    # different variable subsets must not share an entry.
    model.__dict__.pop("_scene_cache", None)
    model.__dict__.pop("_traj_cache", None)
    if hasattr(model, "trajectory_candidates"):
        model.trajectory_candidates = power_set_candidates(n)
    ms, g = timed(lambda: model.ground(INSTRUCTION, world, parses=parses, space=space), repeats)
    evals = sum(p.factor_evaluations for p in g.phrases)
    out = {"ms": ms, "inference_ms": g.inference_ms, "evaluations": evals,
           "explicit": sorted(c.describe() for c in g.explicit)}
    if hasattr(model, "trajectory_candidates") and n <= CANDIDATES_MAX_N:
        out["ms_with_candidates"] = timed_fresh_candidates(model, INSTRUCTION, world, parses, space,
                                                           max(1, min(repeats, 3)))
    return out


def run(out_dir: Path, *, quick: bool = False) -> Path:
    out_dir = Path(out_dir)
    a_path = corpus_path("A", out_dir)
    ns = list(range(1, 13))
    g3_max = 8 if quick else 12
    repeats = 3 if quick else 7
    data: dict[str, Any] = {"n": ns, "dcg": {}, "g3": {}, "quick": quick}
    dcg = train(a_path, None, kind="dcg", held_out=False)
    for n in ns:
        data["dcg"][n] = _time_model(dcg, n, repeats)
    why = model_available("g3")
    if why is None:
        try:
            g3 = train(a_path, None, kind="g3", held_out=False)
            for n in ns:
                if n > g3_max:
                    break
                data["g3"][n] = _time_model(g3, n, max(1, repeats if n <= 8 else 2))
        except Exception as e:  # the table says what failed
            data["g3_error"] = f"{type(e).__name__}: {e}"
    else:
        data["g3_error"] = why
    saved6 = saved6_gen = None
    if 6 in data["g3"]:
        saved6 = 1 - data["dcg"][6]["ms"] / data["g3"][6]["ms"]
        saved6_gen = 1 - data["dcg"][6]["ms"] / data["g3"][6]["ms_with_candidates"]
    data["saved_at_6"] = saved6
    data["saved_at_6_with_candidates"] = saved6_gen
    _plot(data, out_dir)
    rows = []
    for n in ns:
        d, g = data["dcg"][n], data["g3"].get(n)
        rows.append([n, f"{d['ms']:.2f}", d["evaluations"], f"{g['ms']:.2f}" if g else "-",
                     f"{g['ms_with_candidates']:.1f}" if g and "ms_with_candidates" in g else "-",
                     g["evaluations"] if g else "-",
                     f"{100 * (1 - d['ms'] / g['ms']):.0f} %" if g else "-",
                     f"{100 * (1 - d['ms'] / g['ms_with_candidates']):.0f} %"
                     if g and "ms_with_candidates" in g else "-"])
    t = table(["n", "DCG [ms]", "DCG factor evals", "G3 scoring [ms]", "G3 with its 2^n candidates [ms]",
               "G3 evals", "saved (scoring)", "saved (with candidates)"], rows)
    saved = (f"{100 * saved6_gen:.0f} % counting G3's candidate trajectories, {100 * saved6:.0f} % "
             f"scoring pre-built candidates only" if saved6 is not None else "not measured")
    note = f"\n\nG3 not run: {data['g3_error']}" if "g3_error" in data else ""
    body = f"""Inference time for "{INSTRUCTION}" (parse given, median of {repeats} runs, 2-core machine) as
the symbol space grows by one constraint variable at a time (proximity, x-half-plane, y-half-plane
to a green box, then a blue, red and yellow box). Both models trained on corpus A.

{t}

Time saved by DCG at n = 6: **{saved}** (paper: {100 * PAPER_SAVED_AT_6:.0f} %).{note}

G3 grounds a verb phrase by scoring whole candidate trajectories, one per subset of the n
constraints (2^n); DCG scores each constraint variable's three values given its children (3n).
"G3 with its 2^n candidates" builds the candidates for every instruction (an end pose per subset
from a grid search of the admissible base region, a cheap stand-in for the paper's planned
trajectories); "scoring" reuses them from a cache. Our factors are vectorised numpy, so scoring
2^n candidates stays cheap up to n ~ 9 and the saving from inference alone appears only beyond
that. We take the paper's 88 % at n = 6 to include G3's per-trajectory work, which our "with
candidates" column models.

![runtime](runtime.png)
"""
    return write_report(out_dir, "runtime", "Runtime against the number of constraints (paper Figs 5-6)", body,
                        data)


def _plot(data: dict[str, Any], out_dir: Path) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, upto, title in ((axes[0], 6, "n = 1..6 (paper Figs 5-6)"), (axes[1], 12, "n = 1..12")):
        for key, field, label in (("dcg", "ms", "DCG"), ("g3", "ms", "G3 scoring"),
                                  ("g3", "ms_with_candidates", "G3 with candidates")):
            ns = [n for n in data["n"] if n <= upto and n in data[key] and field in data[key][n]]
            if ns:
                ax.plot(ns, [data[key][n][field] for n in ns], "o-", label=label)
        ax.set_xlabel("number of constraints n")
        ax.set_ylabel("inference time [ms]")
        ax.set_title(title)
        if upto == 12:
            ax.set_yscale("log")
        ax.legend()
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_dir / "runtime.png", dpi=110)
    plt.close(fig)
