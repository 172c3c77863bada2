"""Issue 24's planning: stage goals chosen with the later stages in view, narrow goal regions
found from the grid, and the grid's shortest paths that `bench planning --quality` measures
plans against."""
from __future__ import annotations

import math

import numpy as np

from drake_dcg.benchmarks import path_quality as pq
from drake_dcg.execution import EXIT_NO_PLAN, EXIT_OK, run_constraints
from drake_dcg.planning import gridpath
from drake_dcg.planning.planner import PlannerOptions, _lookahead_goals, plan
from drake_dcg.resources import sdf_dir
from drake_dcg.scene.schema import load_scene, parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import with_implicit_constraints
from drake_dcg.world import WorldModel

EMPTY = dict(robot="mobile_manipulator", robot_pose=[0.0, 0.0, 0.0], workspace=[-3, 3, -3, 3], objects=[
    dict(name="red_box", type="box", color="red", size=[0.4, 0.4, 0.4], pose=[2.5, 2.5, 0.0])])
WALL = dict(robot="mobile_manipulator", robot_pose=[-2.0, 0.0, 0.0], workspace=[-3, 3, -3, 3], objects=[
    dict(name="blue_crate", type="box", color="blue", size=[0.2, 4.0, 0.5], pose=[0.0, -1.0, 0.0])])


# -- the grid ------------------------------------------------------------------------------

def test_grid_path_in_the_open_is_the_straight_line():
    grid = gridpath.FreeGrid(WorldModel.from_scene(parse_scene(EMPTY)), 0.33)
    assert abs(grid.shortest_through([(-2.0, -1.0), (1.0, 0.5)]) - math.hypot(3.0, 1.5)) < 0.01
    # The 8-connected length alone is longer (no direction between the grid's eight).
    assert grid.through([(-2.0, -1.0), (1.0, 0.5)]) > math.hypot(3.0, 1.5) + 0.05


def test_grid_path_goes_round_a_wall():
    world = WorldModel.from_scene(parse_scene(WALL))
    grid = gridpath.FreeGrid(world, 0.33)
    # The wall spans y in [-3, 1] at x = 0 (0.2 m thick): round its top end, grown by 0.33 m.
    corner = np.array([0.0, 1.0 + 0.33])
    a, b = np.array([-2.0, 0.0]), np.array([2.0, 0.0])
    around = np.linalg.norm(corner - a) + np.linalg.norm(b - corner)
    d = grid.shortest_through([a, b])
    assert around - 0.02 <= d <= 1.05 * around  # cell centres cannot hug the grown corners' arcs
    assert grid.sees(a, (-0.5, 1.6)) and not grid.sees(a, b)


def test_through_sets_chooses_goals_for_the_whole_path():
    """Stage 1 may end at either end of the room; stage 2 ends at the right: the nearest stage-1
    goal (left, next to the start) is not on the shortest path through both."""
    world = WorldModel.from_scene(parse_scene(EMPTY))
    grid = gridpath.FreeGrid(world, 0.33)
    x, y = grid.P[:, 0], grid.P[:, 1]
    stage1 = ((np.abs(x + 1.0) < 0.02) | (np.abs(x - 1.5) < 0.02)) & (np.abs(y) < 0.02)
    stage2 = (np.abs(x - 2.0) < 0.02) & (np.abs(y) < 0.02)
    length, chosen = gridpath.through_sets(grid, (-0.5, 0.0), [stage1, stage2])
    assert grid.P[chosen[0]][0] > 1.0 and abs(length - 2.5) < 0.02
    assert gridpath.through_sets(grid, (0.0, 0.0), [stage1, np.zeros(grid.n, bool)]) == (math.inf, [])


# -- look-ahead -------------------------------------------------------------------------------

def kitchen():
    scene = load_scene(sdf_dir() / "scenes" / "kitchen.yaml")
    return scene, with_implicit_constraints(list(pq.KITCHEN_SET), scene.names)


def test_kitchen_goals_are_chosen_with_the_next_stages_in_view():
    """Issue 24's example: greedily, stage 2 ended at the table's side toward the red box and
    stage 3 went back round the table (7.8-12.5 m); with the sink in view it ends on the far side."""
    scene, cs = kitchen()
    world = WorldModel.from_scene(scene)
    goals = _lookahead_goals(world, cs, PlannerOptions())
    table, sink, box = (world.object(n) for n in ("orange_table", "white_sink", "red_box"))
    assert box.footprint_distance(np.array(goals[0][:2])) <= 0.65 + 1e-6
    assert table.footprint_distance(np.array(goals[1][:2])) <= 0.65 + 1e-6
    assert goals[1][0] < table.pose[0]  # the sink's side (the sink is at x = -0.8)
    assert sink.footprint_distance(np.array(goals[2][:2])) <= 0.65 + 1e-6


def test_kitchen_plan_is_near_the_shortest_path_through_the_stages():
    scene, cs = kitchen()
    world = WorldModel.from_scene(scene)
    r = plan(world, cs)
    assert r.success, r.message
    path = pq.base_path_length(r)
    grid = pq.lower_bound_grid(world)
    cells = pq.admissible_cells(world, cs)
    _, best = gridpath.through_sets(grid, world.robot_pose[:2], cells)
    best_m = grid.shortest_through([world.robot_pose[:2]] + [grid.P[k] for k in best])
    assert path < 8.0 and path <= 1.15 * best_m, (path, best_m)
    assert path >= grid.shortest_through(pq.stage_goals(world, r)) - 0.05  # the bound is one


# -- narrow goal regions ---------------------------------------------------------------------

def test_a_narrow_goal_region_beside_a_crate_plans():
    """Near the red box and at least 1.6 m (a path distance) from the crate 0.55 m beside it: a
    sliver 15 cm deep behind the box at SPEC's bounds, none at the planner's default margins.
    This exited 3 ("no terminal configuration"); the planning insets now shrink to fit."""
    scene = parse_scene(pq.NARROW_SCENE)
    cs = with_implicit_constraints(pq.narrow_set(1.6), scene.names)
    out = run_constraints(scene, cs, simulate_motion=False)
    assert out.exit_code == EXIT_OK, out.violations
    world = WorldModel.from_scene(scene)
    end = np.array(out.plan.end_pose[:2])
    assert world.object("red_box").footprint_distance(end) <= 0.8
    assert world.object("blue_crate").footprint_distance(end) >= 1.6


def test_no_terminal_configuration_only_where_the_grid_finds_none():
    """1.9 m from the crate leaves no cell near the box: a conflict, named, before any solve."""
    scene = parse_scene(pq.NARROW_SCENE)
    world = WorldModel.from_scene(scene)
    wide = with_implicit_constraints(pq.narrow_set(1.6), scene.names)
    empty = with_implicit_constraints(pq.narrow_set(1.9), scene.names)
    assert all(c.any() for c in pq.admissible_cells(world, wide))
    assert not all(c.any() for c in pq.admissible_cells(world, empty))
    out = run_constraints(scene, empty, simulate_motion=False)
    assert out.exit_code == EXIT_NO_PLAN
    assert "no base position in the workspace satisfies these" in out.plan.message


# -- the benchmark -----------------------------------------------------------------------------

def test_quality_rows_and_targets():
    scene = parse_scene(pq.NARROW_SCENE)
    row = pq.measure("narrow", scene, with_implicit_constraints(pq.narrow_set(1.5), scene.names))
    assert row["planned"] and row["grid_admissible"] and row["stages"] == 1
    assert 0.99 <= row["ratio"] < 1.3 and row["stage_cpu_s"][0] > 0
    rows = [dict(row, id="kitchen-3-stages", stages=3, stage_cpu_s=[0.2, 0.3, 0.4]),
            dict(row, id="x", planned=False, message="no terminal configuration")]
    s = pq.summarize(rows)
    assert s["grid_admissible"] == 2 and s["grid_admissible_planned"] == 1
    assert not s["targets_met"]["grid_admissible_planned"] and s["targets_met"]["median_ratio"]
    assert s["stage_median_cpu_s"] == np.median([0.2, 0.3, 0.4, row["stage_cpu_s"][0]])
