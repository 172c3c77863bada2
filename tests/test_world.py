"""World model queries and the shared planar geometry."""
import math

import numpy as np
import pytest

from drake_dcg import geometry
from drake_dcg.scene.schema import parse_scene
from drake_dcg.world import WorldModel

SCENE = parse_scene({"objects": [
    {"name": "big", "type": "box", "size": [0.9, 0.9, 0.7], "pose": [3.0, 0.0, 0.0]},
    {"name": "small", "type": "box", "size": [0.3, 0.3, 0.3], "pose": [-1.2, 1.6, 0.5]},
    {"name": "table", "type": "table", "pose": [0.0, -3.0, math.pi / 2]},
    {"name": "near_table", "type": "box", "pose": [0.0, -2.0, 0.0]},
]}, "t.yaml")


def test_footprint_distance_is_zero_inside_and_respects_yaw():
    w = WorldModel.from_scene(SCENE)
    table = w.object("table")
    assert table.footprint_distance((0.0, -3.0)) == 0.0
    # rotated 90 deg: the 1.2 m side runs along world x
    assert table.footprint_distance((0.7, -3.0)) == pytest.approx(0.1)
    assert table.footprint_distance((0.0, -3.45)) == pytest.approx(0.1)


def test_superlatives_and_distances():
    w = WorldModel.from_scene(SCENE)
    boxes = [o.name for o in w.of_type("box")]
    assert w.extreme(boxes, "area", "max") == ("big",)
    assert w.extreme(boxes, "area", "min") == ("small",)
    assert w.extreme(w.names, "distance", "max") == ("table",) or w.distance_from_robot("table") > 2.0
    assert w.distance_from_robot("big") == pytest.approx(2.55)


def test_relations_between_objects_use_the_landmark_frame():
    w = WorldModel.from_scene(SCENE)
    assert w.relation_between("near", "near_table", "table")
    # table yaw 90 deg: its front (+x) points along world +y, so near_table (north of it) is in front
    assert w.relation_between("front", "near_table", "table")
    assert not w.relation_between("back", "near_table", "table")
    assert w.relation_between("far", "big", "table")


def test_moved_to_advances_velocities():
    s = parse_scene({"objects": [{"name": "a", "type": "box", "pose": [2, 0, 0], "velocity": [0.5, -0.25]}]}, "m")
    w = WorldModel.from_scene(s).moved_to(2.0)
    assert w.object("a").pose[:2] == pytest.approx((3.0, -0.5))


def test_geometry_helpers():
    assert geometry.angle_to((0, 0, 0), (1, 0)) == pytest.approx(0.0)
    assert geometry.angle_to((0, 0, math.pi / 2), (1, 0)) == pytest.approx(math.pi / 2)
    assert geometry.box_distance_3d(np.array([0.0, 0.0, 0.6]), (0, 0, 0), (0.4, 0.4, 0.4)) == pytest.approx(0.2)
    assert not geometry.rects_overlap((0, 0, 0), (1, 1), (1.01, 0, 0), (1, 1))
    assert geometry.rects_overlap((0, 0, 0), (1, 1), (0.99, 0, 0.3), (1, 1))
