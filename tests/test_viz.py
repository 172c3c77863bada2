"""The top-down plot: goal region computed from the constraints, PNG written."""
import numpy as np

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
