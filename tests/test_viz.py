"""The top-down plot: goal region computed from the constraints, PNG written."""
import numpy as np
import pytest

from drake_dcg.resources import default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.regions import base_region_mask
from drake_dcg.viz import plot_run
from drake_dcg.world import WorldModel


def test_goal_region_is_where_both_proximities_hold():
    world = WorldModel.from_scene(load_scene(default_scene_path()))
    cs = [Constraint("proximity", "base", "red_box"), Constraint("proximity", "base", "blue_crate")]
    xs = np.linspace(0, 4, 81)
    ys = np.linspace(-2, 3, 101)
    mask = base_region_mask(world, cs, "terminal", xs, ys)
    assert mask.any()
    iy, ix = np.argwhere(mask)[0]
    p = (xs[ix], ys[iy])
    assert world.object("red_box").footprint_distance(p) <= 0.8
    assert world.object("blue_crate").footprint_distance(p) <= 0.8
    assert not mask[np.abs(ys - 2.9).argmin(), np.abs(xs - 0.1).argmin()]


def test_plot_writes_a_png(tmp_path):
    scene = load_scene(default_scene_path())
    traj = {"base": [[0, 0, 0], [1.0, 0.3, 0.2], [1.6, 0.4, 0.3]], "objects": {"red_box": [[2, 1, 0], [2, 1, 0]]}}
    out = plot_run(scene, [Constraint("proximity", "base", "red_box")], traj, tmp_path / "p.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 5000


def test_goal_region_mesh_covers_the_goal_cells():
    from drake_dcg.regions import goal_region_mesh

    world = WorldModel.from_scene(load_scene(default_scene_path()))
    mesh = goal_region_mesh(world, [Constraint("proximity", "base", "red_box")], cell=0.1)
    vertices, faces = mesh
    assert vertices.shape[0] == 3 and faces.shape[0] == 3
    area = 0.0
    for f in faces.T:
        p, q, r = vertices[:2, f].T
        u, v = q - p, r - p
        area += abs(u[0] * v[1] - u[1] * v[0]) / 2
    # the region within 0.8 m of a 0.4 m box: 0.16 + 4*0.4*0.8 + pi*0.8^2 = 3.45 m^2
    assert abs(area - 3.45) < 0.2
    assert goal_region_mesh(world, [Constraint("proximity", "gripper", "red_box")]) is None


def test_goal_region_drawn_into_meshcat():
    from pydrake.geometry import Meshcat

    from drake_dcg.regions import draw_goal_region

    world = WorldModel.from_scene(load_scene(default_scene_path()))
    meshcat = Meshcat()
    assert draw_goal_region(meshcat, world, [Constraint("proximity", "base", "red_box")])
    assert meshcat.HasPath("/drake_dcg/goal_region")


def _axes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    return fig, ax


def _green_contains(ax, point) -> bool | None:
    """Whether the shaded goal region contains POINT (None when there is no goal region)."""
    from matplotlib.contour import ContourSet

    sets = [c for c in ax.collections if isinstance(c, ContourSet)]
    if not sets:
        return None
    return any(p.contains_point(point) for c in sets for p in c.get_paths())


def test_a_moving_targets_goal_region_is_drawn_where_it_was_judged():
    from drake_dcg.viz import draw_run, judged_world

    scene = load_scene(default_scene_path())
    traj = {"base": [[0, 0, 0], [3.2, 1.0, 0.0]],
            "objects": {"red_box": [[2.0, 1.0, 0.0], [3.0, 1.0, 0.0], [4.0, 1.0, 0.0]]}}
    world = WorldModel.from_scene(scene)
    assert judged_world(world, traj).object("red_box").pose == (4.0, 1.0, 0.0)
    fig, ax = _axes()
    draw_run(ax, scene, [Constraint("proximity", "base", "red_box")], traj)
    assert _green_contains(ax, (4.0, 1.7)) and not _green_contains(ax, (1.2, 1.0))  # ended at x = 4, began at 2
    assert "moving objects at the end" in ax.get_legend_handles_labels()[1]


@pytest.mark.parametrize("constraints", [
    [Constraint("orientation", "base", "red_box")],
    [Constraint("contact", "gripper", "red_box")],
    [Constraint("proximity", "gripper", "red_box"), Constraint("orientation", "base", "blue_crate")],
])
def test_a_set_that_does_not_place_the_base_paints_no_goal_region(constraints):
    from drake_dcg.viz import draw_run

    fig, ax = _axes()
    draw_run(ax, load_scene(default_scene_path()), constraints, None)
    assert _green_contains(ax, (0.0, 0.0)) is None
    assert "no goal region" in ax.get_title()


def test_the_replay_camera_looks_down_on_the_whole_scene():
    from drake_dcg.viz import REPLAY_FOV_DEG, scene_extent, top_down_camera

    world = WorldModel.from_scene(load_scene(default_scene_path()))
    camera, target = top_down_camera(world)
    x0, x1, y0, y1 = scene_extent(world)
    assert x0 <= target[0] <= x1 and y0 <= target[1] <= y1 and target[2] == 0.0
    view = target - camera
    assert view[2] < 0 and abs(view[2]) > 2 * np.hypot(view[0], view[1])  # looking down, not sideways
    # every corner of the scene's extent within the field of view
    half_fov = np.radians(REPLAY_FOV_DEG) / 2
    for x, y in [(x0, y0), (x0, y1), (x1, y0), (x1, y1)]:
        to = np.array([x, y, 0.0]) - camera
        angle = np.arccos(np.dot(to, view) / np.linalg.norm(to) / np.linalg.norm(view))
        assert angle <= half_fov + 1e-6
