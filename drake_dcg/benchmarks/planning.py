"""Planning and execution over the dev cases (not a test): the issue's "done when" sweep.

For every expected constraint set of a cases file, plan, simulate and judge
(the `run` pipeline, `execution.run_constraints`), and report: plan success
rate, dense-checked collision-free rate (the planner's 300-sample check with
SPEC thresholds), satisfied rate in simulation, median / worst solve time,
median motion duration, simulation real-time factor. `--random N` adds N
sampled scenes (seeded) with a "go near one object" set, `--robot youbot`
runs every case on the youBot (the transfer platform).

    drake-dcg bench planning [--cases F] [--robot R] [--random N] [--no-sim] [--json F]
    drake-dcg bench planning --schema2 N [--json F]

`--schema2 N` plans (without simulating) over N sampled scenes of four
objects a single goal (near one object), a three-stage set (near A, then face
B, then near C) and four alternatives (near any one of the four), and reports
each stage's median solve time, the alternatives' wall time in one process and
in worker processes, all as ratios to the single-goal median of the same run
(the target: a stage's median solve <= 0.3 s).
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

from drake_dcg.cases import load_cases
from drake_dcg.execution import run_constraints
from drake_dcg.symbols import Constraint, with_implicit_constraints

# The development cases of a checkout (run from its top folder), or --cases.
DEFAULT_CASES = Path("tests") / "data" / "cases" / "freeform.jsonl"


def _jobs(args):
    for case in load_cases(args.cases):
        scene = case.scene if args.robot is None else replace(case.scene, robot=args.robot)
        yield case.id, scene, list(case.constraints)
    if args.random:
        from drake_dcg.scene.sampler import sample_scene

        for seed in range(args.random):
            scene = sample_scene(seed, 4, robot=args.robot or "mobile_manipulator", robot_pose=(0.0, 0.0, 0.0))
            target = scene.objects[seed % len(scene.objects)].name
            cs = with_implicit_constraints([Constraint("proximity", "base", target)], scene.names)
            yield f"random-{seed:03d}", scene, cs


def schema2_sweep(n: int, robot: str | None = None) -> dict:
    """Staged and alternative sets against single goals in the same scenes (module docstring)."""
    from drake_dcg.planning.alternatives import plan_alternatives
    from drake_dcg.planning.planner import plan
    from drake_dcg.scene.sampler import sample_scene
    from drake_dcg.world import WorldModel

    single, stage, staged_ok, alt_wall, alt_par, alt_ok = [], [], [], [], [], []
    for seed in range(n):
        scene = sample_scene(1000 + seed, 4, robot=robot or "mobile_manipulator", robot_pose=(0.0, 0.0, 0.0))
        world = WorldModel.from_scene(scene)
        a, b, c, d = (o.name for o in scene.objects[:4])
        full = lambda cs: with_implicit_constraints(cs, scene.names)  # noqa: E731
        r = plan(world, full([Constraint("proximity", "base", a)]))
        single.append(r.solve_s)
        staged = plan(world, full([Constraint("proximity", "base", a, stage=1),
                                   Constraint("orientation", "base", b, stage=2),
                                   Constraint("proximity", "base", c, stage=3)]))
        staged_ok.append(staged.success)
        stage += [s.solve_s for s in staged.stages if s.success]
        alts = [full([Constraint("proximity", "base", x)]) for x in (a, b, c, d)]
        ap = plan_alternatives(world, alts, workers=1)
        alt_wall.append(ap.wall_s)
        alt_ok.append(ap.success)
        alt_par.append(plan_alternatives(world, alts).wall_s)
        print(f"schema2 seed {seed}: single {r.solve_s:.3f} s, stages "
              f"{[round(s.solve_s, 3) for s in staged.stages]} ({'ok' if staged.success else staged.message[:60]}), "
              f"4 alternatives {ap.wall_s:.3f} s in one process, {alt_par[-1]:.3f} s in workers", flush=True)
    base = statistics.median(single)
    med_stage = statistics.median(stage) if stage else float("nan")
    return {"n": n, "single_median_solve_s": base, "stage_median_solve_s": med_stage,
            "stage_to_single_ratio": med_stage / base, "staged_success_rate": sum(staged_ok) / n,
            "alternatives4_median_wall_s": statistics.median(alt_wall),
            "alternatives4_to_single_ratio": statistics.median(alt_wall) / base,
            "alternatives4_workers_median_wall_s": statistics.median(alt_par),
            "alternatives4_workers_to_single_ratio": statistics.median(alt_par) / base,
            "alternatives_success_rate": sum(alt_ok) / n,
            "stage_target_met": med_stage <= 0.3}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=Path, default=DEFAULT_CASES)
    ap.add_argument("--robot", choices=["mobile_manipulator", "youbot"], default=None,
                    help="run every case on this robot instead of the scene's")
    ap.add_argument("--random", type=int, default=0, metavar="N", help="also N sampled scenes")
    ap.add_argument("--no-sim", action="store_true", help="judge the planned motion instead of simulating")
    ap.add_argument("--replan", type=float, default=None, metavar="S", help="replan every S seconds")
    ap.add_argument("--json", type=Path, default=None, help="write per-case rows and the summary")
    ap.add_argument("--schema2", type=int, default=0, metavar="N",
                    help="instead: staged and alternative sets over N sampled scenes (ratios to single goals)")
    args = ap.parse_args(argv)
    if args.schema2:
        summary = schema2_sweep(args.schema2, args.robot)
        print(json.dumps(summary, indent=2))
        if args.json:
            args.json.write_text(json.dumps({"schema2": summary}, indent=2) + "\n", encoding="utf-8")
        return 0 if summary["stage_target_met"] else 1
    if not args.cases.exists():
        print(f"cases file not found: {args.cases} (run from a checkout or pass --cases)", file=sys.stderr)
        return 2

    rows = []
    for cid, scene, cs in _jobs(args):
        t = time.perf_counter()
        out = run_constraints(scene, cs, simulate_motion=not args.no_sim, replan_period=args.replan)
        wall = time.perf_counter() - t
        p = out.plan
        collision_free = p.success and all(m >= 0 for k, m in p.check.items() if "never touching" in k)
        row = {"id": cid, "exit": out.exit_code, "success": p.success, "collision_free": bool(collision_free),
               "satisfied": out.satisfied, "solve_s": p.solve_s, "duration_s": p.duration_s,
               "rtf": out.sim_real_time_factor, "wall_s": wall, "violations": out.violations}
        rows.append(row)
        print(f"{cid:12s} exit {out.exit_code}  solve {p.solve_s:6.3f} s  motion {p.duration_s:5.2f} s  "
              f"rtf {row['rtf'] or 0:4.1f}  {'; '.join(out.violations)[:100]}", flush=True)
    n = len(rows)
    solves = [r["solve_s"] for r in rows]
    durations = [r["duration_s"] for r in rows if r["success"]]
    rtfs = [r["rtf"] for r in rows if r["rtf"]]
    summary = {
        "n": n,
        "plan_success_rate": sum(r["success"] for r in rows) / n,
        "dense_collision_free_rate": sum(r["collision_free"] for r in rows) / n,
        "satisfied_rate": sum(r["satisfied"] for r in rows) / n,
        "median_solve_s": statistics.median(solves),
        "worst_solve_s": max(solves),
        "median_duration_s": statistics.median(durations) if durations else None,
        "median_real_time_factor": statistics.median(rtfs) if rtfs else None,
    }
    print(json.dumps(summary, indent=2))
    if args.json:
        args.json.write_text(json.dumps({"summary": summary, "cases": rows}, indent=2) + "\n", encoding="utf-8")
    return 0 if summary["satisfied_rate"] == 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
