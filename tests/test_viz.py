"""The top-down plot: goal region computed from the constraints, PNG written."""
import numpy as np

from drake_dcg.resources import default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.viz import base_region_mask, plot_run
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
