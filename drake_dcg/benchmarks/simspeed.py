"""How fast a pick-and-place simulates against real time (not a test).

Runs one `run --constraints` pick-and-place (SPEC 9.8: holding, then on, friction grasp in SAP)
and, as the baseline of the same run, a navigation-only set in the same scene; prints each
one's simulated seconds, wall-clock seconds of the simulation loop and their ratio (the
real-time factor, >= 1 is at least real time), the same per second of this process's CPU time
(what a loaded machine's wall clock hides), and the pick-and-place's factor as a ratio of the
navigation run's. Planning time is printed apart (it is not simulation).

    drake-dcg bench simspeed [--repeats N]
"""
from __future__ import annotations

import argparse
import statistics
import time

from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints

SCENE = {
    "robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "workspace": [-3, 3, -3, 3],
    "objects": [
        {"name": "oak_table", "type": "table", "size": [0.6, 0.8, 0.5], "pose": [1.05, 0.0, 0.0]},
        {"name": "blue_block", "type": "block", "color": "blue", "pose": [0.9, 0.1, 0.0], "rests_on": "oak_table"},
        {"name": "red_cup", "type": "cup", "color": "red", "pose": [1.15, -0.2, 0.0], "rests_on": "oak_table"},
        {"name": "red_box", "type": "box", "color": "red", "size": [0.4, 0.4, 0.4], "pose": [-0.3, 1.5, 0.0]},
        {"name": "orange_cone", "type": "cone", "size": [0.3, 0.3, 0.5], "pose": [1.5, 1.2, 0.0]},
    ]}


def _sets(scene):
    pick_place = [Constraint("holding", "gripper", "blue_block", stage=1),
                  Constraint("on", "blue_block", "red_box", stage=2)]
    navigation = [Constraint("proximity", "base", "red_box")]
    return {"pick-and-place": with_implicit_constraints(pick_place, scene.names),
            "navigation": with_implicit_constraints(navigation, scene.names)}


def measure(name: str, scene, constraints) -> dict:
    """One run: plan wall time, simulated time, simulation wall time, exit code."""
    from drake_dcg.execution import run_constraints

    t0 = time.perf_counter()
    out = run_constraints(scene, constraints)
    wall = time.perf_counter() - t0
    rec = out.recording
    if rec is None:
        raise SystemExit(f"bench simspeed: the {name} run did not plan: {out.plan.message}")
    return {"exit": out.exit_code, "plan_s": float(out.plan.solve_s), "sim_s": float(rec.t[-1]),
            "sim_wall_s": float(rec.real_time_s), "rtf": float(rec.t[-1]) / max(rec.real_time_s, 1e-9),
            "cpu_rtf": float(rec.t[-1]) / max(rec.cpu_time_s, 1e-9),
            "wall_s": wall}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3, help="runs of each set (default 3; medians are printed)")
    args = ap.parse_args(argv)
    scene = parse_scene(SCENE, "bench simspeed")
    rows = {}
    for name, cs in _sets(scene).items():
        runs = [measure(name, scene, cs) for _ in range(max(args.repeats, 1))]
        rows[name] = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
        rows[name]["exit"] = runs[-1]["exit"]
    print(f"{'run':16s} {'exit':>4s} {'plan s':>7s} {'sim s':>7s} {'sim wall s':>10s} {'x real time':>11s} "
          f"{'x per CPU s':>11s}")
    for name, r in rows.items():
        print(f"{name:16s} {r['exit']:4d} {r['plan_s']:7.2f} {r['sim_s']:7.2f} {r['sim_wall_s']:10.2f} "
              f"{r['rtf']:11.2f} {r['cpu_rtf']:11.2f}")
    ratio = rows["pick-and-place"]["rtf"] / rows["navigation"]["rtf"]
    print(f"pick-and-place real-time factor / navigation's: {ratio:.2f}")
    print(f"target: pick-and-place at least 1.0 x real time: {'met' if rows['pick-and-place']['rtf'] >= 1 else 'NOT met'}")
    return 0
