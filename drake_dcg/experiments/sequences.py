"""Sequences (SPEC 8.2): how stage count K = 1..6 affects inference, planning and execution.

Over generated scenes of six objects, the instruction "go to the A, then go to
the B, then ..." (K stages, a different object each) is grounded with the
default model and, in any case, its staged set is built directly from
constraints (near object k at the end of stage k) and planned stage by stage,
simulated, and judged stage by stage. Reported per K: the median inference time
(when the model grounds such sentences; "-" where it refuses them), the median
planning time per stage, and the share of runs satisfied in simulation.
"""
from __future__ import annotations

import statistics
import time
from pathlib import Path
from typing import Any

from drake_dcg.experiments.common import pyplot, table, write_report

MAX_STAGES = 6


def _scenes(n: int):
    """Seeded scenes of six objects whose colour-and-type descriptions are unique."""
    from drake_dcg.scene.sampler import sample_scene

    out, seed = [], 2000
    while len(out) < n:
        scene = sample_scene(seed, MAX_STAGES, robot_pose=(0.0, 0.0, 0.0))
        seed += 1
        words = [(o.color, o.type) for o in scene.objects]
        if all(c for c, _ in words) and len(set(words)) == len(words):
            out.append(scene)
    return out


def instruction(scene, k: int) -> str:
    names = [f"the {o.color} {o.type}" for o in scene.objects[:k]]
    return "go to " + ", then go to ".join(names)


def staged_set(scene, k: int):
    from drake_dcg.symbols import Constraint, with_implicit_constraints

    stage = (lambda i: i + 1) if k > 1 else (lambda i: None)
    return with_implicit_constraints([Constraint("proximity", "base", o.name, stage=stage(i))
                                      for i, o in enumerate(scene.objects[:k])], scene.names)


def run(out_dir: Path, *, quick: bool = False) -> Path:
    from drake_dcg.execution import run_constraints
    from drake_dcg.inference import load_model
    from drake_dcg.resources import default_model_dir
    from drake_dcg.world import WorldModel

    out_dir = Path(out_dir)
    ks = (1, 2) if quick else tuple(range(1, MAX_STAGES + 1))
    scenes = _scenes(1 if quick else 4)
    model = load_model(default_model_dir())
    data: dict[str, Any] = {"stages": {}, "scenes": len(scenes), "simulated": not quick}
    from drake_dcg.inference.alternatives import ground_instruction  # stages need the layer above the DCG

    ground_instruction(model, instruction(scenes[0], 1), WorldModel.from_scene(scenes[0]))  # warm caches
    for k in ks:
        infer_ms, stage_s, satisfied, grounded, refusals = [], [], [], 0, []
        for scene in scenes:
            world = WorldModel.from_scene(scene)
            text = instruction(scene, k)
            cs = staged_set(scene, k)
            t0 = time.perf_counter()
            try:
                g = ground_instruction(model, text, world).answered()
                infer_ms.append((time.perf_counter() - t0) * 1000.0)
                grounded += int(g.constraint_set == frozenset(cs))
            except ValueError as e:  # the model may not know staged sentences
                refusals.append(f"{type(e).__name__}: {str(e)[:80]}")
            out = run_constraints(scene, cs, simulate_motion=not quick)
            stage_s += [s.solve_s for s in out.plan.stages] if out.plan.stages else [out.plan.solve_s]
            satisfied.append(out.satisfied)
        data["stages"][k] = {
            "inference_ms_median": statistics.median(infer_ms) if infer_ms else None,
            "grounded_exactly": grounded, "refused": len(refusals), "refusal": refusals[0] if refusals else None,
            "plan_s_per_stage_median": statistics.median(stage_s),
            "satisfied_rate": sum(satisfied) / len(satisfied), "runs": len(satisfied)}
    _plot(data, out_dir / "sequences.png")
    rows = [[k, "-" if d["inference_ms_median"] is None else f"{d['inference_ms_median']:.1f}",
             f"{d['grounded_exactly']}/{d['runs']}", f"{d['plan_s_per_stage_median']:.3f}",
             f"{100 * d['satisfied_rate']:.0f} %"] for k, d in data["stages"].items()]
    t = table(["stages K", "inference [ms] (median)", "grounded exactly", "planning per stage [s] (median)",
               "satisfied in simulation" if not quick else "satisfied (planned motion)"], rows)
    refused = [k for k, d in data["stages"].items() if d["refused"]]
    note = (f"\nThe default model refused the sentences of K = {', '.join(map(str, refused))} "
            f"({data['stages'][refused[0]]['refusal']}); their sets were built from constraints.\n"
            if refused else "")
    body = f""""go to the A, then go to the B, ..." with K stages over {len(scenes)} generated scenes of six objects;
each staged set planned stage by stage (`planning.planner`), {'simulated' if not quick else 'sampled from the plan'}
and judged stage by stage (terminal constraints of stage k at t_k, SPEC 8.2).

{t}
{note}
![sequences](sequences.png)
"""
    return write_report(out_dir, "sequences", "Sequences of goals (stages)", body, data)


def _plot(data, out: Path) -> None:
    plt = pyplot()
    ks = list(data["stages"])
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    inf = [data["stages"][k]["inference_ms_median"] for k in ks]
    axes[0].plot([k for k, v in zip(ks, inf) if v is not None], [v for v in inf if v is not None], "o-")
    axes[0].set_title("inference [ms]", fontsize=10)
    axes[1].plot(ks, [data["stages"][k]["plan_s_per_stage_median"] for k in ks], "o-")
    axes[1].set_title("planning per stage [s]", fontsize=10)
    axes[2].plot(ks, [100 * data["stages"][k]["satisfied_rate"] for k in ks], "o-")
    axes[2].set_ylim(0, 105)
    axes[2].set_title("satisfied [%]", fontsize=10)
    for ax in axes:
        ax.set_xlabel("stages K")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
