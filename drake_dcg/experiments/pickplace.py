"""Pick and place (issue 19): sampled schema-3 scenes, one random feasible pick-and-place set each,
planned, simulated with friction grasps (SAP) and judged from the simulated poses.

Each scene comes from `scene.sampler.sample_manipulation_scene(seed)`; the set picks up an item
this robot can grasp (nothing resting on it) and puts it on another surface in reach, the floor,
or a block (a stack): holding(gripper, X) in stage 1, on(X, Y) in stage 2, with the implicit
collision constraints. Reported: success with failures by reason (exit code and message), the
median and 90th-percentile planning time of one pick-and-place, the simulation's speed against
real time, success by object type and by surface. Runs go to `--workers N` local processes or Ray.
"""
from __future__ import annotations

import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from drake_dcg.experiments.common import SCALE, pct, pyplot, table, write_report

SCENES = 100
QUICK_SCENES = 3


def task_for(seed: int):
    """(scene, constraints, labels) of seed's sampled scene, or None when it offers no feasible set."""
    from drake_dcg.scene.graspability import is_graspable, place_problems
    from drake_dcg.scene.sampler import sample_manipulation_scene
    from drake_dcg.symbols import FLOOR, Constraint, with_implicit_constraints

    rng = np.random.default_rng(10_000 + seed)
    scene = sample_manipulation_scene(seed)
    below = {o.rests_on for o in scene.objects if o.rests_on}
    items = [o for o in scene.objects if o.type in ("block", "cup", "can") and o.name not in below
             and is_graspable(scene, o.name)]
    if not items:
        return None
    x = items[int(rng.integers(len(items)))]
    surfaces = [o.name for o in scene.objects if o.is_surface and o.name not in (x.name, x.rests_on)
                and not place_problems(scene, o.name) and (o.type != "block" or x.type == "block")
                and o.name not in below]
    targets = surfaces + ([FLOOR] if x.rests_on else [])
    if not targets:
        return None
    y = targets[int(rng.integers(len(targets)))]
    cs = with_implicit_constraints([Constraint("holding", "gripper", x.name, stage=1),
                                    Constraint("on", x.name, y, stage=2)], scene.names)
    source = scene.object(x.rests_on).type if x.rests_on else FLOOR
    dest = FLOOR if y == FLOOR else scene.object(y).type
    cluttered = sum(1 for o in scene.objects if o.rests_on and o.rests_on in (x.rests_on, y)) > 1
    kind = "stack" if dest in ("block",) or (x.rests_on and scene.object(x.rests_on).type == "block") else (
        "cluttered" if cluttered else "single")
    return scene, cs, {"object": x.type, "from": source, "to": dest, "kind": kind, "set": f"{x.name} -> {y}"}


def _run_one(_state, seed: int) -> dict:
    from drake_dcg.execution import run_constraints

    task = task_for(seed)
    if task is None:
        return {"seed": seed, "skipped": True}
    scene, cs, labels = task
    t0 = time.perf_counter()
    out = run_constraints(scene, cs)
    rec = out.recording
    reason = "satisfied" if out.satisfied else (out.violations[0] if out.violations else out.plan.message)
    return {"seed": seed, "skipped": False, **labels, "exit_code": out.exit_code, "satisfied": out.satisfied,
            "plan_s": float(out.plan.solve_s), "motion_s": float(out.plan.duration_s),
            "sim_s": float(rec.t[-1]) if rec is not None else 0.0,
            "sim_wall_s": float(rec.real_time_s) if rec is not None else 0.0,
            "wall_s": time.perf_counter() - t0, "reason": str(reason)[:200]}


def _reason_kind(r: dict) -> str:
    if r["satisfied"]:
        return "satisfied"
    text = r["reason"]
    for key in ("lost from the gripper", "no room", "no reachable grasp", "no reachable placement",
                "no collision-free route", "not moved by the set", "never touching", "resting on", "holding"):
        if key in text:
            return f"exit {r['exit_code']}: {key}"
    return f"exit {r['exit_code']}: other"


def run(out_dir: Path, *, quick: bool = False, scenes: int | None = None) -> Path:
    from drake_dcg.workers import Done, run_tasks

    out_dir = Path(out_dir)
    n = scenes or (QUICK_SCENES if quick else SCENES)
    results, errors = [], []
    for o in run_tasks(_run_one, range(n), workers=SCALE.get("workers"), ray=SCALE.get("ray")):
        if isinstance(o, Done):
            results.append(o.value)
        else:
            errors.append(o.error)
    runs = sorted((r for r in results if not r["skipped"]), key=lambda r: r["seed"])
    ok = [r for r in runs if r["satisfied"]]
    plan_s = [r["plan_s"] for r in runs if r["exit_code"] in (0, 4)]
    sim_s, sim_wall = sum(r["sim_s"] for r in runs), sum(r["sim_wall_s"] for r in runs)
    by_kind, by_obj, by_surface = defaultdict(list), defaultdict(list), defaultdict(list)
    for r in runs:
        by_kind[r["kind"]].append(r["satisfied"])
        by_obj[r["object"]].append(r["satisfied"])
        by_surface[r["to"]].append(r["satisfied"])
    reasons = Counter(_reason_kind(r) for r in runs)
    data: dict[str, Any] = {"scenes": n, "runs": runs, "errors": errors,
                            "success": len(ok) / len(runs) if runs else None,
                            "plan_median_s": float(np.median(plan_s)) if plan_s else None,
                            "plan_p90_s": float(np.percentile(plan_s, 90)) if plan_s else None,
                            "sim_speed": sim_s / sim_wall if sim_wall > 0 else None,
                            "reasons": dict(reasons)}
    _plot(by_obj, by_surface, out_dir / "pickplace.png")
    kind_rows = [[k, len(v), pct(sum(v) / len(v))] for k, v in sorted(by_kind.items())]
    reason_rows = [[k, c] for k, c in reasons.most_common()]
    body = f"""{n} sampled schema-3 scenes (`sample_manipulation_scene(seed)`, seeds 0..{n - 1}); {len(runs)}
offered a feasible pick-and-place set (holding, then on), {n - len(runs)} did not; each was planned,
simulated with friction grasps (SAP, `"grasp": "friction"`) and judged from the simulated poses.

Judged satisfied: **{pct(data['success'])}** ({len(ok)} of {len(runs)}).

{table(["kind", "runs", "satisfied"], kind_rows)}

{table(["outcome", "runs"], reason_rows)}

Planning one pick-and-place: median {_s(data['plan_median_s'])}, 90th percentile {_s(data['plan_p90_s'])}.
Simulation speed: {'-' if data['sim_speed'] is None else f"{data['sim_speed']:.2f}"} x real time
(simulated seconds per wall-clock second, on this machine under its load at the time).

![pickplace](pickplace.png)
"""
    return write_report(out_dir, "pickplace", "Pick and place", body, data)


def _s(v) -> str:
    return "-" if v is None else f"{v:.2f} s"


def _plot(by_obj, by_surface, path: Path) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
    for ax, groups, title in ((axes[0], by_obj, "by object type"), (axes[1], by_surface, "by destination surface")):
        keys = sorted(groups)
        ax.bar(keys, [100.0 * sum(groups[k]) / len(groups[k]) for k in keys], color="#4a7")
        for i, k in enumerate(keys):
            ax.text(i, 2, f"n={len(groups[k])}", ha="center", fontsize=8)
        ax.set_ylim(0, 100)
        ax.set_ylabel("judged satisfied [%]")
        ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
