"""Planning and execution over the dev cases (not a test): the issue's "done when" sweep.

For every expected constraint set of a cases file, plan, simulate and judge
(the `run` pipeline, `execution.run_constraints`), and report: plan success
rate, dense-checked collision-free rate (the planner's 300-sample check with
SPEC thresholds), satisfied rate in simulation, median / worst solve time,
median motion duration, simulation real-time factor. `--random N` adds N
sampled scenes (seeded) with a "go near one object" set, `--robot youbot`
runs every case on the youBot (the transfer platform). A schema-2 cases file
(`stage` fields, `alternatives`; SPEC 8) runs the same way, stages judged at
their own ends and the shortest alternative executed.

    drake-dcg bench planning [--cases F] [--robot R] [--random N] [--no-sim] [--json F]
    drake-dcg bench planning --schema2 N [--json F]
    drake-dcg bench planning --quality [--random N] [--compare] [--lookahead off] [--json F]

`--quality` plans (without simulating) the kitchen example, narrow goal regions,
the bench cases and N sampled staged sets, and reports each plan's base path
against the shortest collision-free path through the same stage goals on a 5 cm
grid, and planning time per stage (`path_quality`); exit 0 when the targets hold.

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
from drake_dcg.jsonio import atomic_write_text
from drake_dcg.resources import bench_cases_path
from drake_dcg.symbols import Constraint, with_implicit_constraints

# The development cases, found through the package (any working folder), or --cases.
DEFAULT_CASES = bench_cases_path()


def _case_sets(path: Path):
    """(id, scene, sets) of a cases file: one set, or a schema-2 case's `alternatives` (SPEC 8.3)."""
    from drake_dcg.jsonio import iter_json_lines
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.symbols import constraints_from_json

    if not any('"alternatives"' in line for line in path.read_text(encoding="utf-8").splitlines()):
        for case in load_cases(path):
            yield case.id, case.scene, [list(case.constraints)]
        return
    for n, d in iter_json_lines(path, ValueError, "cases file"):
        scene = load_scene(path.parent / d["scene"])
        sets = d["alternatives"] if "alternatives" in d else [d["constraints"]]
        yield str(d["id"]), scene, [constraints_from_json(cs, f"{path}:{n}") for cs in sets]


def _jobs(args):
    for cid, scene, sets in _case_sets(args.cases):
        scene = scene if args.robot is None else replace(scene, robot=args.robot)
        yield cid, scene, sets
    if args.random:
        from drake_dcg.scene.sampler import sample_scene

        for seed in range(args.random):
            scene = sample_scene(seed, 4, robot=args.robot or "mobile_manipulator", robot_pose=(0.0, 0.0, 0.0))
            target = scene.objects[seed % len(scene.objects)].name
            cs = with_implicit_constraints([Constraint("proximity", "base", target)], scene.names)
            yield f"random-{seed:03d}", scene, [cs]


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
    ap.add_argument("--cases", type=Path, default=DEFAULT_CASES, help="cases file to plan (default: the shipped development cases)")
    ap.add_argument("--robot", choices=["mobile_manipulator", "youbot"], default=None,
                    help="run every case on this robot instead of the scene's")
    ap.add_argument("--random", type=int, default=0, metavar="N", help="also N sampled scenes")
    ap.add_argument("--no-sim", action="store_true", help="judge the planned motion instead of simulating")
    ap.add_argument("--replan", type=float, default=None, metavar="S", help="replan every S seconds")
    ap.add_argument("--json", type=Path, default=None, help="write per-case rows and the summary")
    ap.add_argument("--schema2", type=int, default=0, metavar="N",
                    help="instead: staged and alternative sets over N sampled scenes (ratios to single goals)")
    ap.add_argument("--one-problem", type=int, default=0, metavar="N",
                    help="instead: 3-stage sets planned stage by stage against one problem, N scenes")
    ap.add_argument("--quality", action="store_true",
                    help="instead: path length against the 5 cm grid's shortest path, time per stage")
    ap.add_argument("--compare", action="store_true", help="with --quality: plan staged problems greedily too")
    ap.add_argument("--lookahead", choices=["on", "off"], default="on",
                    help="with --quality: choose stage goals with later stages in view (on) or greedily (off)")
    ap.add_argument("--plot", type=Path, default=None, metavar="F",
                    help="with --quality: also draw the kitchen example greedy and with look-ahead (PNG)")
    args = ap.parse_args(argv)
    if args.quality and args.plot:
        from drake_dcg.benchmarks import path_quality

        print(json.dumps({"plot": str(args.plot), **path_quality.plot_before_after(args.plot)}, indent=2))
    if args.quality:
        from drake_dcg.benchmarks import path_quality

        summary = path_quality.sweep(args.random, compare=args.compare, lookahead=args.lookahead == "on")
        print(json.dumps({k: v for k, v in summary.items() if k not in ("rows", "greedy")}, indent=2))
        if "greedy" in summary:
            print(json.dumps({"greedy": {k: v for k, v in summary["greedy"].items() if k != "rows"}}, indent=2))
        if args.json:
            atomic_write_text(args.json, json.dumps({"quality": summary}, indent=2) + "\n")
        return 0 if all(summary["targets_met"].values()) else 1
    if args.one_problem:
        summary = one_problem_sweep(args.one_problem)
        print(json.dumps({k: v for k, v in summary.items() if k != "rows"}, indent=2))
        if args.json:
            args.json.write_text(json.dumps({"one_problem": summary}, indent=2) + "\n", encoding="utf-8")
        return 0
    if args.schema2:
        summary = schema2_sweep(args.schema2, args.robot)
        print(json.dumps(summary, indent=2))
        if args.json:
            args.json.write_text(json.dumps({"schema2": summary}, indent=2) + "\n", encoding="utf-8")
        return 0 if summary["stage_target_met"] else 1
    if not args.cases.exists():
        print(f"cases file not found: {args.cases}", file=sys.stderr)
        return 2

    rows = []
    for cid, scene, sets in _jobs(args):
        t = time.perf_counter()
        out = run_constraints(scene, sets[0], simulate_motion=not args.no_sim, replan_period=args.replan,
                              alternatives=sets if len(sets) > 1 else None)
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
        atomic_write_text(args.json, json.dumps({"summary": summary, "cases": rows}, indent=2) + "\n")
    return 0 if summary["satisfied_rate"] == 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())


def one_problem(world, cs, options=None):
    """The alternative to stage-by-stage planning, for comparison: one
    KinematicTrajectoryOptimization over the whole motion, stage k's terminal
    relations at the normalised time s_k (from the stages' duration guesses), its
    path relations at samples of [s_(k-1), s_k], collisions at samples of [0, 1],
    seeded through each stage's IK goal. Returns (success, solve_s, duration_s)."""
    import numpy as np
    from pydrake.planning import KinematicTrajectoryOptimization
    from pydrake.solvers import SnoptSolver
    from pydrake.trajectories import BsplineTrajectory

    from drake_dcg.planning import planner as P
    from drake_dcg.symbols import stage_constraints, stages_of

    o = options or P.PlannerOptions()
    t0 = time.perf_counter()
    K = stages_of(cs)
    probs, goals, q = [], [], None
    w = world
    for k in range(1, K + 1):
        prob = P._Problem(w, stage_constraints(cs, k), 0.0, o, q)
        for i, seed in enumerate(prob.seeds()):
            goal, _ = P._solve_ik(prob, seed, i)
            if goal is not None:
                break
        if goal is None:
            return False, time.perf_counter() - t0, 0.0
        probs.append(prob)
        goals.append(goal)
        q = goal
        w = replace(w, robot_pose=prob.bm.pose(goal))
    guesses = [P._duration_guess(world, stage_constraints(cs, k)) for k in range(1, K + 1)]
    s_ends = np.cumsum(guesses) / sum(guesses)
    first = probs[0]
    nq, n = first.nq, o.num_control_points * K
    trajopt = KinematicTrajectoryOptimization(nq, n, 4)
    prog = trajopt.get_mutable_prog()
    trajopt.AddDurationCost(o.duration_weight)
    trajopt.AddPathLengthCost(o.path_length_weight)
    plant, bm = first.plant, first.bm
    trajopt.AddPositionBounds(plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits())
    vmax = np.minimum(plant.GetVelocityUpperLimits(), 1e3) * o.velocity_fraction
    trajopt.AddVelocityBounds(-vmax, vmax)
    amax = np.full(nq, o.arm_acceleration)
    amax[[bm.ix, bm.iy, bm.iyaw]] = o.base_acceleration
    trajopt.AddAccelerationBounds(-amax, amax)
    trajopt.AddDurationConstraint(o.min_duration_s, o.max_duration_s * K)
    trajopt.AddPathPositionConstraint(first.q0, first.q0, 0)
    trajopt.AddPathVelocityConstraint(np.zeros(nq), np.zeros(nq), 0)
    trajopt.AddPathVelocityConstraint(np.zeros(nq), np.zeros(nq), 1)
    begin = 0.0
    for prob, s_k in zip(probs, s_ends):
        for _, e in prob.terminal:
            trajopt.AddPathPositionConstraint(e, float(s_k))
        for _, e in prob.path:
            for s in np.linspace(begin, s_k, o.path_samples // 2)[1:]:
                trajopt.AddPathPositionConstraint(e, float(s))
        begin = s_k
    for s in np.linspace(0, 1, o.collision_samples * K)[1:]:
        trajopt.AddPathPositionConstraint(first.collision_static, float(s))
    points = [first.q0] + goals
    knots = np.concatenate([[0.0], s_ends])
    guess = np.array([np.interp(u, knots, [p[j] for p in points]) for u in np.linspace(0, 1, n)
                      for j in range(nq)]).reshape(n, nq)
    trajopt.SetInitialGuess(BsplineTrajectory(trajopt.basis(), guess.T))
    prog.SetInitialGuess(trajopt.duration(), sum(guesses))
    result = SnoptSolver().Solve(prog, None, P._snopt_options(replace(o, snopt_time_limit_s=o.snopt_time_limit_s * K)))
    ok, _ = P._feasible(prog, result, tol=o.accept_tol)
    duration = float(result.GetSolution(trajopt.duration())) if ok else 0.0
    return ok, time.perf_counter() - t0, duration


def one_problem_sweep(n: int) -> dict:
    """Stage by stage (the planner) against one problem (`one_problem`) on the same 3-stage sets."""
    from drake_dcg.planning.planner import plan
    from drake_dcg.scene.sampler import sample_scene
    from drake_dcg.world import WorldModel

    rows = []
    for seed in range(n):
        scene = sample_scene(1000 + seed, 4, robot_pose=(0.0, 0.0, 0.0))
        world = WorldModel.from_scene(scene)
        a, b, c = (o.name for o in scene.objects[:3])
        cs = with_implicit_constraints([Constraint("proximity", "base", a, stage=1),
                                        Constraint("orientation", "base", b, stage=2),
                                        Constraint("proximity", "base", c, stage=3)], scene.names)
        staged = plan(world, cs)
        ok, solve, duration = one_problem(world, cs)
        rows.append({"staged_ok": staged.success, "staged_solve_s": staged.solve_s, "staged_duration_s": staged.duration_s,
                     "one_ok": ok, "one_solve_s": solve, "one_duration_s": duration})
        print(f"seed {seed}: stage by stage {staged.success} {staged.solve_s:.2f} s -> {staged.duration_s:.2f} s motion;"
              f" one problem {ok} {solve:.2f} s -> {duration:.2f} s motion", flush=True)
    med = lambda key, cond: statistics.median([r[key] for r in rows if r[cond]]) if any(r[cond] for r in rows) else None  # noqa: E731
    return {"n": n, "staged_success_rate": sum(r["staged_ok"] for r in rows) / n,
            "one_problem_success_rate": sum(r["one_ok"] for r in rows) / n,
            "staged_median_solve_s": med("staged_solve_s", "staged_ok"),
            "one_problem_median_solve_s": med("one_solve_s", "one_ok"),
            "staged_median_duration_s": med("staged_duration_s", "staged_ok"),
            "one_problem_median_duration_s": med("one_duration_s", "one_ok"), "rows": rows}
