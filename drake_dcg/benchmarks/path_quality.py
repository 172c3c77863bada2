"""Path quality of planned motions (`drake-dcg bench planning --quality`): issue 24's figures.

Per problem: the planned base path length against the shortest collision-free path through
the same stage goals (the start, then each stage's end pose as planned) on the conflict
checker's 5 cm grid, objects grown by the base's inscribed radius plus SPEC's 2 cm clearance
(a bound from below no robot pose can beat, pulled taut so the grid's 8 directions do not
lengthen it; `planning.gridpath`), their ratio, and each stage's planning time (CPU seconds of
this process, so a loaded machine does not inflate them; wall seconds beside). Also whether the
grid finds every stage's admissible set non-empty (base relations at SPEC's bounds, cells the
base can stand on): such a problem must plan; and, beside, the path against the shortest one
through the best goals the grid finds for the whole path (`gridpath.through_sets` over those
sets: what choosing each stage's goal costs; SPEC's bounds, so a plan's goals, inside the
planning margins, cost a few centimetres more per goal).

Problems: the kitchen example of issue 24 ("I need you to go to the red box, then go to the
table, and finally stop at the sink.", the set `ground` gives), narrow goal regions (near a box
and a stated path distance from a crate beside it), the shipped bench cases, and `--random N`
sampled scenes with a two-stage and a three-stage set each. `--compare` plans the staged
problems greedily too (`PlannerOptions(lookahead=False)`, each stage's goal chosen without
the next in view) in the same run. Targets: median ratio <= 1.3, worst <= 2; per stage median
<= 0.5 s, worst <= 3 s; the kitchen example under 8 m and 3 s; every problem whose admissible
set the grid finds is planned.
"""
from __future__ import annotations

import math
import statistics
import time
from pathlib import Path

import numpy as np

from drake_dcg.symbols import Constraint, with_implicit_constraints

C = Constraint
TARGETS = {"median_ratio": 1.3, "worst_ratio": 2.0, "stage_median_s": 0.5, "stage_worst_s": 3.0,
           "kitchen_path_m": 8.0, "kitchen_solve_s": 3.0}
KITCHEN_INSTRUCTION = "I need you to go to the red box, then go to the table, and finally stop at the sink."
# What `drake-dcg ground KITCHEN_INSTRUCTION --scene kitchen` gives with the shipped model.
KITCHEN_SET = (C("proximity", "base", "red_box", stage=1), C("proximity", "base", "orange_table", stage=2),
               C("proximity", "base", "white_sink", stage=3))
# A box with a crate beside it (0.55 m apart): "go to the red box while staying at least D m from
# the blue crate" leaves a sliver behind the box (D = 1.5 .. 1.7 m: 25 .. 5 cm deep at SPEC's
# bounds, empty at the planner's default margins); D = 1.9 m leaves nothing.
NARROW_SCENE = dict(robot="mobile_manipulator", robot_pose=[-1.0, -1.5, 0.0], workspace=[-3, 4, -3, 3], objects=[
    dict(name="red_box", type="box", color="red", size=[0.4, 0.4, 0.4], pose=[2.0, 0.0, 0.0]),
    dict(name="blue_crate", type="box", color="blue", size=[0.6, 0.5, 0.5], pose=[2.0, 1.0, 0.0])])


def narrow_set(distance: float) -> list[Constraint]:
    return [C("proximity", "base", "red_box"), C("proximity", "base", "blue_crate", "path", "inverted", distance)]


def problems(random: int = 0):
    """(id, scene, set) of every problem of the sweep (module docstring)."""
    from drake_dcg.cases import load_cases
    from drake_dcg.resources import bench_cases_path, sdf_dir
    from drake_dcg.scene.sampler import sample_scene
    from drake_dcg.scene.schema import load_scene, parse_scene

    kitchen = load_scene(sdf_dir() / "scenes" / "kitchen.yaml")
    yield "kitchen-3-stages", kitchen, with_implicit_constraints(list(KITCHEN_SET), kitchen.names)
    narrow = parse_scene(NARROW_SCENE, "narrow")
    for d in (1.5, 1.6, 1.7, 1.9):
        yield f"narrow-{d:.1f}m", narrow, with_implicit_constraints(narrow_set(d), narrow.names)
    for case in load_cases(bench_cases_path()):
        yield case.id, case.scene, list(case.constraints)
    for seed in range(random):
        scene = sample_scene(2000 + seed, 5, robot_pose=(0.0, 0.0, 0.0))
        a, b, c = (o.name for o in scene.objects[:3])
        yield f"random-{seed:02d}-2", scene, with_implicit_constraints(
            [C("proximity", "base", a, stage=1), C("proximity", "base", b, stage=2)], scene.names)
        yield f"random-{seed:02d}-3", scene, with_implicit_constraints(
            [C("proximity", "base", a, stage=1), C("orientation", "base", b, stage=2),
             C("proximity", "base", c, stage=3)], scene.names)


def lower_bound_grid(world):
    """The grid the bound is measured on: objects grown by the base's inscribed radius + 2 cm."""
    from drake_dcg.planning import gridpath
    from drake_dcg.scene.schema import ROBOT_FOOTPRINTS
    from drake_dcg.symbols import CONTACT_M

    return gridpath.FreeGrid(world, 0.5 * min(ROBOT_FOOTPRINTS[world.robot]) + CONTACT_M)


def admissible_cells(world, cs) -> list:
    """Each stage's admissible set on the grid: its base relations at SPEC's bounds
    (`planner._cells_at_radii`), on cells where the base clears every object (the lower bound's
    grid); None for a stage with no base relation (where its base may stand the grid cannot say)."""
    from drake_dcg.planning import gridpath
    from drake_dcg.planning.planner import _cells_at_radii
    from drake_dcg.scene.schema import ROBOT_FOOTPRINTS
    from drake_dcg.symbols import CONTACT_M, stage_constraints, stages_of

    free = gridpath.free_cells(world, 0.5 * min(ROBOT_FOOTPRINTS[world.robot]) + CONTACT_M)
    out = []
    for k in range(1, max(stages_of(cs), 1) + 1):
        here = stage_constraints(cs, k) if stages_of(cs) >= 2 else list(cs)
        base = [c for c in here if c.parent == "base" and c.relation in ("proximity", "half_plane_x",
                                                                         "half_plane_y", "orientation")]
        spec = {c: c.bound for c in base if c.relation == "proximity"}
        out.append(_cells_at_radii(world, here, spec, base) & free if base else None)
    return out


def base_path_length(result) -> float:
    """Length of the planned base path (base_x, base_y are world coordinates)."""
    names = list(result.joint_names)
    xy = np.asarray(result.q, float)[:, [names.index("base_x"), names.index("base_y")]]
    return float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1)))


def stage_goals(world, result) -> list:
    """The start and each stage's end (base x, y) of a plan."""
    ends = [r.end_pose for r in result.stages] if result.stages else [result.end_pose]
    return [tuple(world.robot_pose[:2])] + [tuple(e[:2]) for e in ends]


def measure(pid, scene, cs, options=None) -> dict:
    """Plan one problem and measure it (module docstring)."""
    from drake_dcg.planning.planner import PlannerOptions, plan
    from drake_dcg.world import WorldModel

    from drake_dcg.planning import gridpath

    world = WorldModel.from_scene(scene)
    options = options or PlannerOptions()
    cells = admissible_cells(world, cs)
    grid = lower_bound_grid(world)
    cpu, wall = time.process_time(), time.perf_counter()
    r = plan(world, cs, options=options)
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    row = {"id": pid, "stages": max(len(r.stages), 1), "planned": bool(r.success),
           "grid_admissible": all(c is None or c.any() for c in cells), "solve_cpu_s": cpu, "solve_wall_s": wall,
           "message": "" if r.success else r.message[:160]}
    row["stage_cpu_s"] = [s.solve_cpu_s for s in r.stages] if r.stages else [r.solve_cpu_s]
    if r.success:
        path = base_path_length(r)
        bound = grid.shortest_through(stage_goals(world, r))
        row.update(path_m=path, bound_m=bound, ratio=_ratio(path, bound))
        if all(c is not None for c in cells):  # the best goals the grid finds, for the whole path
            _, best_cells = gridpath.through_sets(grid, world.robot_pose[:2], cells)
            best = grid.shortest_through([tuple(world.robot_pose[:2])] + [tuple(grid.P[k]) for k in best_cells])
            row.update(best_goals_bound_m=best, ratio_best_goals=_ratio(path, best))
    return row


def _best(rows, staged: bool = False) -> list:
    return [r["ratio_best_goals"] for r in rows if "ratio_best_goals" in r and (r["stages"] >= 2 or not staged)]


def _median(xs):
    return statistics.median(xs) if xs else None


def _ratio(path: float, bound: float) -> float:
    """path / bound; a motion that (nearly) stays put against a bound of (nearly) zero counts 1."""
    if bound > 0.05:
        return path / bound
    return 1.0 if path < 0.05 else math.inf


def sweep(random: int = 0, compare: bool = False, lookahead: bool = True, verbose: bool = True) -> dict:
    from drake_dcg.planning.planner import PlannerOptions

    rows, greedy = [], []
    for pid, scene, cs in problems(random):
        row = measure(pid, scene, cs, PlannerOptions(lookahead=lookahead))
        rows.append(row)
        if compare and row["stages"] >= 2:
            greedy.append(measure(pid, scene, cs, PlannerOptions(lookahead=False)))
        if verbose:
            g = row_line(greedy[-1], greedy=True) if compare and row["stages"] >= 2 else ""
            print(f"{pid:18s} {'planned' if row['planned'] else 'FAILED '} stages {row['stages']}  "
                  f"{row_line(row)}  cpu {row['solve_cpu_s']:5.2f} s  wall {row['solve_wall_s']:5.2f} s"
                  f"{g}  {row['message'][:70]}", flush=True)
    return summarize(rows, greedy)


def row_line(row: dict, greedy: bool = False) -> str:
    """A row's lengths and ratios for the progress lines (nan where it did not plan)."""
    def v(key):
        return row.get(key, float("nan"))

    if greedy:
        return f"  greedy {v('path_m'):5.2f} m (best goals {v('ratio_best_goals'):4.2f})"
    return (f"path {v('path_m'):5.2f} m  bound {v('bound_m'):5.2f} m  ratio {v('ratio'):4.2f} "
            f"(best goals {v('ratio_best_goals'):4.2f})")


def summarize(rows, greedy=()) -> dict:
    ratios = [r["ratio"] for r in rows if r["planned"]]
    staged = [r["ratio"] for r in rows if r["planned"] and r["stages"] >= 2]
    stage_s = [s for r in rows for s in r["stage_cpu_s"]]
    kitchen = next(r for r in rows if r["id"] == "kitchen-3-stages")
    must = [r for r in rows if r["grid_admissible"]]
    out = {"n": len(rows), "planned": sum(r["planned"] for r in rows),
           "grid_admissible": len(must), "grid_admissible_planned": sum(r["planned"] for r in must),
           "median_ratio": statistics.median(ratios), "worst_ratio": max(ratios),
           "staged_median_ratio": statistics.median(staged) if staged else None,
           "staged_worst_ratio": max(staged) if staged else None,
           "staged_median_ratio_best_goals": _median(_best(rows, staged=True)),
           "staged_worst_ratio_best_goals": max(_best(rows, staged=True), default=None),
           "stage_median_cpu_s": statistics.median(stage_s), "stage_worst_cpu_s": max(stage_s),
           "kitchen_path_m": kitchen.get("path_m"), "kitchen_solve_cpu_s": kitchen["solve_cpu_s"],
           "kitchen_solve_wall_s": kitchen["solve_wall_s"], "targets": TARGETS}
    if greedy:
        g = [r["ratio"] for r in greedy if r["planned"]]
        out["greedy"] = {"n": len(greedy), "planned": sum(r["planned"] for r in greedy),
                         "median_ratio_best_goals": _median(_best(greedy)),
                         "worst_ratio_best_goals": max(_best(greedy), default=None),
                         "median_ratio": statistics.median(g) if g else None, "worst_ratio": max(g) if g else None,
                         "stage_median_cpu_s": statistics.median([s for r in greedy for s in r["stage_cpu_s"]]),
                         "kitchen_path_m": next((r.get("path_m") for r in greedy if r["id"] == "kitchen-3-stages"), None),
                         "rows": list(greedy)}
    out["targets_met"] = {
        "median_ratio": out["median_ratio"] <= TARGETS["median_ratio"],
        "worst_ratio": out["worst_ratio"] <= TARGETS["worst_ratio"],
        "stage_median_s": out["stage_median_cpu_s"] <= TARGETS["stage_median_s"],
        "stage_worst_s": out["stage_worst_cpu_s"] <= TARGETS["stage_worst_s"],
        "kitchen_path_m": (kitchen.get("path_m") or math.inf) < TARGETS["kitchen_path_m"],
        "kitchen_solve_s": kitchen["solve_cpu_s"] < TARGETS["kitchen_solve_s"],
        "grid_admissible_planned": out["grid_admissible_planned"] == out["grid_admissible"]}
    out["rows"] = rows
    return out



def plot_before_after(out, greedy=None, lookahead=None) -> dict:
    """docs/staged_lookahead.png: the kitchen example planned greedily (before) and with look-ahead
    (after), from above, each stage's end marked; returns both paths' lengths and solve times."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drake_dcg.jsonio import atomic_write
    from drake_dcg.planning.planner import PlannerOptions, plan
    from drake_dcg.resources import sdf_dir
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.viz import draw_run
    from drake_dcg.world import WorldModel

    scene = load_scene(sdf_dir() / "scenes" / "kitchen.yaml")
    world = WorldModel.from_scene(scene)
    cs = with_implicit_constraints(list(KITCHEN_SET), scene.names)
    results = {"greedy (before)": greedy or plan(world, cs, options=PlannerOptions(lookahead=False)),
               "look-ahead (after)": lookahead or plan(world, cs)}
    paths, figures = {}, {}
    for label, r in results.items():
        names = list(r.joint_names)
        cols = [names.index("base_x"), names.index("base_y"), names.index("base_yaw")]
        length = base_path_length(r)
        paths[f"{label}: {length:.2f} m"] = {"base": np.asarray(r.q, float)[:, cols].tolist()}
        figures[label] = {"path_m": length, "solve_cpu_s": r.solve_cpu_s, "motion_s": r.duration_s,
                          "stage_ends": [tuple(round(float(v), 2) for v in s.end_pose[:2]) for s in r.stages]}
    fig, ax = plt.subplots(figsize=(6.4, 6.4), dpi=110)
    implicit = [c for c in cs if c.is_implicit_collision]
    draw_run(ax, scene, implicit, None, extra_paths=paths,
             title=f'"{KITCHEN_INSTRUCTION}"\nstage ends: greedy (x), look-ahead (+)')
    for (label, f), marker in zip(figures.items(), ("x", "+")):
        e = np.array(f["stage_ends"])
        ax.plot(e[:, 0], e[:, 1], marker, color="black", ms=10, mew=2)
    ax.title.set_fontsize(8)
    try:
        atomic_write(Path(out), lambda fh: fig.savefig(fh, format="png"))
    finally:
        plt.close(fig)
    return figures
