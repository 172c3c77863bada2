"""Seeded random scenes: reproducible, valid, with room to move."""
from __future__ import annotations

import numpy as np
import pytest

from drake_dcg.geometry import rects_overlap
from drake_dcg.scene.sampler import DEFAULT_GAP, SamplerError, sample_scene
from drake_dcg.scene.schema import NAME_PATTERN, ROBOT_FOOTPRINTS, parse_scene


def test_same_seed_same_scene():
    a, b = sample_scene(7, 6), sample_scene(7, 6)
    assert a == b and a.to_dict() == b.to_dict()
    assert sample_scene(8, 6) != a
    g1, g2 = np.random.default_rng(3), np.random.default_rng(3)
    assert sample_scene(g1, 4) == sample_scene(g2, 4)
    # A generator advances: two scenes drawn from one differ.
    g = np.random.default_rng(3)
    assert sample_scene(g, 4) != sample_scene(g, 4)


@pytest.mark.parametrize("seed", range(15))
def test_no_overlaps_and_robot_free(seed):
    scene = sample_scene(seed, 8, robot="youbot" if seed % 2 else "mobile_manipulator", n_moving=seed % 3)
    objects = scene.objects
    margin = DEFAULT_GAP / 2 - 1e-6
    for i, a in enumerate(objects):
        assert not rects_overlap(scene.robot_pose, ROBOT_FOOTPRINTS[scene.robot], a.pose, a.size, margin)
        for b in objects[i + 1:]:
            assert not rects_overlap(a.pose, a.size, b.pose, b.size, margin), (a.name, b.name)
        x0, x1, y0, y1 = scene.workspace
        assert x0 <= a.pose[0] <= x1 and y0 <= a.pose[1] <= y1
    assert sum(o.moving for o in objects) == seed % 3
    # The scene survives a round trip through the schema (what a YAML file would hold).
    assert parse_scene(scene.to_dict()) == scene


def test_names_types_sizes():
    scene = sample_scene(11, 12, types=["box", "cone"], colorless_prob=0.3)
    names = scene.names
    assert len(set(names)) == len(names)
    assert all(NAME_PATTERN.match(n) for n in names)
    assert {o.type for o in scene.objects} <= {"box", "cone"}
    for o in scene.objects:
        base = f"{o.color}_{o.type}" if o.color else o.type
        assert o.name == base or (o.name.startswith(base + "_") and o.name[len(base) + 1:].isdigit())
        default = {"box": (0.4, 0.4, 0.4), "cone": (0.3, 0.3, 0.5)}[o.type]
        assert all(0.7 * d <= s <= 1.35 * d for s, d in zip(o.size, default))
    assert any(o.color is None for o in scene.objects)


def test_robot_pose_and_workspace():
    scene = sample_scene(5, 3, robot_pose=(0.0, 0.0, 0.0), workspace=(-3, 3, -2, 2))
    assert scene.robot_pose == (0.0, 0.0, 0.0) and scene.workspace == (-3.0, 3.0, -2.0, 2.0)
    assert all(abs(o.pose[0]) <= 3 and abs(o.pose[1]) <= 2 for o in scene.objects)


def test_bad_parameters():
    with pytest.raises(SamplerError, match="unknown type 'dragon'"):
        sample_scene(0, 2, types=["dragon"])
    with pytest.raises(SamplerError, match="no room for object"):
        sample_scene(0, 40, workspace=(-1.5, 1.5, -1.5, 1.5), types=["couch"])
    with pytest.raises(SamplerError, match="robot 'r2d2'"):
        sample_scene(0, 2, robot="r2d2")
    with pytest.raises(SamplerError, match="seed"):
        sample_scene("abc", 2)
    assert sample_scene(0, 0).objects == ()


@pytest.mark.parametrize("seed", [1109, 1777, 1839, 1859])
def test_a_pose_rounded_to_the_centimetre_never_pushes_a_footprint_out_of_the_workspace(seed):
    """These seeds drew a bottle so near the edge that rounding its pose put a corner outside, and
    the scene rules refused the sampled scene (corpus B seed 3 stopped on one)."""
    scene = sample_scene(seed, 12, workspace=[-2.5, 2.5, -2.5, 2.5], types=["bottle"], gap=0.05)
    assert len(scene.objects) == 12
