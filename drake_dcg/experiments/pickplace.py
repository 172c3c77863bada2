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
            "sim_cpu_s": float(rec.cpu_time_s) if rec is not None else 0.0,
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


RUNS_LOG = "pickplace_runs.jsonl"  # one line per finished seed: a stopped run resumes from it


def _finished(log: Path) -> dict[int, dict]:
    import json

    done = {}
    if log.exists():
        for line in log.read_text(encoding="utf-8").splitlines():
            try:
                r = json.loads(line)
            except ValueError:
                continue  # a line cut short by a stop
            done[int(r["seed"])] = r
    return done


def run(out_dir: Path, *, quick: bool = False, scenes: int | None = None) -> Path:
    """Seeds 0..n-1 (n = `scenes`, else SCENES or QUICK_SCENES); each finished seed is appended to
    RUNS_LOG in out_dir, and seeds already there are not run again (kept, not re-measured)."""
    import json

    from drake_dcg.workers import Done, run_tasks

    out_dir = Path(out_dir)
    n = scenes or (QUICK_SCENES if quick else SCENES)
    log = out_dir / RUNS_LOG
    done = {k: v for k, v in _finished(log).items() if k < n}
    results, errors = list(done.values()), []
    todo = [seed for seed in range(n) if seed not in done]
    with log.open("a", encoding="utf-8") as f:
        for o in run_tasks(_run_one, todo, workers=SCALE.get("workers"), ray=SCALE.get("ray")):
            if isinstance(o, Done):
                results.append(o.value)
                f.write(json.dumps(o.value) + "\n")
                f.flush()
            else:
                errors.append(o.error)
    return report(out_dir, n, results, errors)


def report(out_dir: Path, n: int, results: list[dict], errors: list | None = None) -> Path:
    """The markdown table, JSON figures and plot of `results` (dicts of `_run_one`) of seeds 0..n-1."""
    errors = list(errors or [])
    runs = sorted((r for r in results if not r["skipped"]), key=lambda r: r["seed"])
    ok = [r for r in runs if r["satisfied"]]
    plan_s = [r["plan_s"] for r in runs if r["exit_code"] in (0, 4)]
    sim_s, sim_wall = sum(r["sim_s"] for r in runs), sum(r["sim_wall_s"] for r in runs)
    sim_cpu = sum(r.get("sim_cpu_s", 0.0) for r in runs)
    by_kind, by_obj, by_from, by_to = defaultdict(list), defaultdict(list), defaultdict(list), defaultdict(list)
    for r in runs:
        by_kind[r["kind"]].append(r["satisfied"])
        by_obj[r["object"]].append(r["satisfied"])
        by_from[r["from"]].append(r["satisfied"])
        by_to[r["to"]].append(r["satisfied"])
    reasons = Counter(_reason_kind(r) for r in runs)
    groups = {"single (tables, shelves, boxes, floor)": [r for r in runs if r["kind"] == "single"],
              "stacks and cluttered surfaces": [r for r in runs if r["kind"] != "single"]}
    data: dict[str, Any] = {"scenes": n, "runs": runs, "errors": errors,
                            "success": len(ok) / len(runs) if runs else None,
                            "success_by_group": {g: (sum(r["satisfied"] for r in rs) / len(rs) if rs else None)
                                                 for g, rs in groups.items()},
                            "plan_median_s": float(np.median(plan_s)) if plan_s else None,
                            "plan_p90_s": float(np.percentile(plan_s, 90)) if plan_s else None,
                            "sim_speed": sim_s / sim_wall if sim_wall > 0 else None,
                            "sim_speed_cpu": sim_s / sim_cpu if sim_cpu > 0 else None,
                            "reasons": dict(reasons)}
    _plot(by_obj, by_from, by_to, out_dir / "pickplace.png")
    target = {"single (tables, shelves, boxes, floor)": 0.95, "stacks and cluttered surfaces": 0.80}
    group_rows = []
    for g, rs in groups.items():
        rate = data["success_by_group"][g]
        met = "-" if rate is None else ("met" if rate >= target[g] else "NOT met")
        group_rows.append([g, len(rs), sum(r["satisfied"] for r in rs), pct(rate), f">= {pct(target[g])}: {met}"])
    kind_rows = [[k, len(v), pct(sum(v) / len(v))] for k, v in sorted(by_kind.items())]
    reason_rows = [[k, c] for k, c in reasons.most_common()]
    speed = data["sim_speed"]
    failed = f", {len(errors)} raised an error" if errors else ""
    body = f"""{n} sampled schema-3 scenes (`sample_manipulation_scene(seed)`, seeds 0..{n - 1}): {len(runs)}
offered a feasible pick-and-place set (holding, then on), {n - len(runs) - len(errors)} did not{failed}.
Each set was planned, simulated with friction grasps (SAP, `"grasp": "friction"`) and judged from
the simulated poses.

Judged satisfied: **{pct(data['success'])}** ({len(ok)} of {len(runs)}).

{table(["sets", "runs", "satisfied", "rate", "target"], group_rows)}

{table(["kind", "runs", "satisfied"], kind_rows)}

{table(["outcome", "runs"], reason_rows)}

Planning one pick-and-place (the {len(plan_s)} that planned): median {_s(data['plan_median_s'])}, 90th
percentile {_s(data['plan_p90_s'])} (target: median at most 5 s).
Simulation speed: {'-' if speed is None else f"{speed:.2f}"} x real time by the wall clock (simulated
seconds per wall-clock second of the simulation loop, on this machine under its load at the time),
{'-' if data['sim_speed_cpu'] is None else f"{data['sim_speed_cpu']:.2f}"} x per second of this process's
CPU time (target: at least 1 x real time).

![pickplace](pickplace.png)
"""
    return write_report(out_dir, "pickplace", "Pick and place", body, data)


def _s(v) -> str:
    return "-" if v is None else f"{v:.2f} s"


def _plot(by_obj, by_from, by_to, path: Path) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.2))
    for ax, groups, title in ((axes[0], by_obj, "by object type"), (axes[1], by_from, "by surface picked from"),
                              (axes[2], by_to, "by surface placed on")):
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
