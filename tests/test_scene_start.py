"""Scenes the planner could not start from are refused by validation, naming the
object (issue 14): an object touching the robot or through its arm, the robot at
the workspace's edge, an object outside the workspace, a name Drake reserves; and
the odd YAML a user writes (`1e6`, `type: [box]`) is read or refused, never a
traceback. Overlaps are found through a sorted sweep (issue 15)."""
from __future__ import annotations

import inspect
import itertools
import math
import random

import pytest

from drake_dcg.cli import main
from drake_dcg.geometry import rects_overlap
from drake_dcg.scene.schema import (RESERVED_NAMES, ROBOT_START_PARTS, START_CLEARANCE_M, WORKSPACE_INSET_M,
                                    SceneError, load_scene, parse_scene)


def scene(*objects, robot="mobile_manipulator", robot_pose=(0, 0, 0), workspace=None):
    data = {"robot": robot, "robot_pose": list(robot_pose),
            "objects": [dict({"type": "box"}, **o) for o in objects]}
    if workspace is not None:
        data["workspace"] = list(workspace)
    return data


def refused(data, *words):
    with pytest.raises(SceneError) as e:
        parse_scene(data, "s.yaml")
    for w in words:
        assert w in str(e.value), (w, str(e.value))
    return str(e.value)


# -- the robot at its start ----------------------------------------------------------
def test_an_object_touching_the_base_is_refused():
    # The base footprint ends at x = 0.31; a 0.4 m box centred at 0.51 touches it.
    refused(scene({"name": "a", "pose": [0.51, 0, 0]}), "object 'a'", "the robot", "0.05 m")
    refused(scene({"name": "a", "pose": [0.53, 0, 0]}), "object 'a'", "within 0.05 m")
    parse_scene(scene({"name": "a", "pose": [0.6, 1.0, 0]}))  # clear of both parts


def test_a_tall_object_through_the_arm_is_refused_a_low_one_under_it_is_not():
    # The arm reaches to x = 0.45 at 0.77 m and higher; a fridge there is in it, a hammer is not.
    tall = {"name": "f", "type": "fridge", "size": [0.2, 0.2, 1.8], "pose": [0.52, 0, 0]}
    refused(scene(tall), "object 'f'", "the robot's arm")
    parse_scene(scene({"name": "h", "type": "hammer", "size": [0.2, 0.1, 0.05], "pose": [0.48, 0, 0]}))


def test_the_arm_check_follows_the_robot_yaw():
    tall = {"name": "f", "type": "fridge", "size": [0.2, 0.2, 1.8], "pose": [0, 0.52, 0]}
    parse_scene(scene(tall))  # beside the arm
    refused(scene(tall, robot_pose=(0, 0, math.pi / 2)), "the robot's arm")  # the arm now points at it


def test_the_start_parts_cover_every_collision_geometry_of_the_robots():
    """ROBOT_START_PARTS against the plant: each geometry's bounding box at the start posture
    lies in a part whose lowest point is at or below the geometry's."""
    import numpy as np
    from pydrake.geometry import Box, Cylinder, Role, Sphere

    from drake_dcg.scene.build import build_planning_plant

    for robot, parts in ROBOT_START_PARTS.items():
        pp = build_planning_plant(robot, (), robot_pose=(0.0, 0.0, 0.0))
        query = pp.scene_graph.get_query_output_port().Eval(pp.scene_graph.GetMyContextFromRoot(pp.context))
        inspector = query.inspector()
        robot_instance_name = robot + "::"
        for gid in inspector.GetAllGeometryIds(Role.kProximity):
            name = inspector.GetName(gid)
            if not name.startswith(robot_instance_name):
                continue
            shape = inspector.GetShape(gid)
            if isinstance(shape, Box):
                h = np.array([shape.width(), shape.depth(), shape.height()]) / 2
            elif isinstance(shape, Cylinder):
                h = np.array([shape.radius(), shape.radius(), shape.length() / 2])
            elif isinstance(shape, Sphere):
                h = np.full(3, shape.radius())
            else:
                raise AssertionError(f"{name}: shape {type(shape).__name__} not handled")
            X = query.GetPoseInWorld(gid)
            corners = np.array(list(itertools.product(*[(-v, v) for v in h])))
            w = corners @ X.rotation().matrix().T + X.translation()
            lo, hi = w.min(axis=0), w.max(axis=0)
            assert any(px - sx / 2 <= lo[0] + 1e-6 and hi[0] <= px + sx / 2 + 1e-6
                       and py - sy / 2 <= lo[1] + 1e-6 and hi[1] <= py + sy / 2 + 1e-6 and z <= lo[2] + 1e-6
                       for px, py, sx, sy, z in parts), f"{name} at {lo}..{hi} is in no part of {robot}"


def test_the_constants_match_the_planner():
    from drake_dcg.planning.relations import Margins, base_workspace
    from drake_dcg.scene.build import GROUND_NAME

    assert START_CLEARANCE_M >= Margins().collision_m
    assert WORKSPACE_INSET_M == inspect.signature(base_workspace).parameters["inset"].default
    assert GROUND_NAME in RESERVED_NAMES


@pytest.mark.parametrize("pose", [(5.9, 5.9, 0), (-5.8, 0, 0), (0, 5.7, 1.0)])
def test_the_robot_at_the_workspace_edge_is_refused(pose):
    refused(scene(robot_pose=pose), "'robot_pose'", "edge of the workspace", "0.35 m")


@pytest.mark.parametrize("pose", [(6.1, 0, 0), (0, -5.9, 0), (7, 7, 0)])
def test_an_object_outside_the_workspace_is_refused(pose):
    refused(scene({"name": "far_box", "pose": list(pose)}), "object 'far_box'", "outside the workspace")


@pytest.mark.parametrize("name", sorted(RESERVED_NAMES))
def test_names_drake_reserves_are_refused(name):
    refused(scene({"name": name, "pose": [2, 1, 0]}), f"'{name}'", "reserved")


# -- odd YAML ------------------------------------------------------------------------
def test_exponent_numbers_are_numbers(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("robot_pose: [0, 0, 0e0]\nworkspace: [-6e0, 6e0, -6e0, 6.0e0]\n"
                    "objects:\n  - {name: a, type: box, size: [4e-1, 4E-1, 0.4], pose: [2e0, 1e0, 0]}\n")
    s = load_scene(path)
    assert s.objects[0].size == (0.4, 0.4, 0.4) and s.objects[0].pose == (2.0, 1.0, 0.0)
    assert s.workspace == (-6.0, 6.0, -6.0, 6.0)


@pytest.mark.parametrize("field, value", [("type", ["box"]), ("color", ["red"]), ("type", {"box": 1}),
                                          ("color", 3)])
def test_a_list_for_a_type_or_colour_is_refused(tmp_path, capsys, field, value):
    obj = {"name": "a", "type": "box", "pose": [2, 1, 0], field: value}
    refused({"objects": [obj]}, "object 'a'", f"'{field}'", "one word")
    path = tmp_path / "s.yaml"
    import yaml

    path.write_text(yaml.safe_dump({"objects": [obj]}))
    assert main(["scene", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and f"'{field}'" in err


def test_a_deeply_nested_yaml_file_is_refused(tmp_path, capsys):
    path = tmp_path / "deep.yaml"
    path.write_text("[" * 20000 + "]" * 20000)
    assert main(["scene", str(path)]) == 2
    assert "Traceback" not in capsys.readouterr().err


# -- --robot -------------------------------------------------------------------------
def test_run_ground_and_scene_take_a_robot(capsys):
    import json

    assert main(["scene", "--robot", "youbot", "--json", "-"]) == 0
    assert json.loads(capsys.readouterr().out)["scene"]["robot"] == "youbot"
    assert main(["ground", "go to the red box", "--robot", "youbot", "--json", "-"]) == 0
    assert "red_box" in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        main(["run", "go to the red box", "--robot", "hal9000"])
    assert e.value.code == 2 and "youbot" in capsys.readouterr().err


def test_the_robot_override_is_validated_for_that_robot():
    # Clear of the youBot's narrow base (0.38 m wide), inside the mobile manipulator's (0.62 m).
    data = scene({"name": "a", "size": [0.2, 0.2, 0.2], "pose": [0, 0.42, 0]}, robot="youbot")
    assert parse_scene(data).robot == "youbot"
    with pytest.raises(SceneError, match="object 'a'"):
        parse_scene(data, robot="mobile_manipulator")


# -- overlaps through a sweep --------------------------------------------------------
def _brute_force_first(objects):
    for i, a in enumerate(objects):
        for b in objects[i + 1:]:
            if rects_overlap(a["pose"], a["size"], b["pose"], b["size"]):
                return b["name"], a["name"]
    return None


@pytest.mark.parametrize("seed", range(30))
def test_the_sweep_names_the_same_overlap_as_all_pairs(seed):
    rng = random.Random(seed)
    objects = [{"name": f"o{i}", "type": "box", "size": [rng.uniform(0.1, 1.2), rng.uniform(0.1, 1.2), 0.4],
                "pose": [rng.uniform(1.5, 5), rng.uniform(1.5, 5), rng.uniform(-3, 3)]} for i in range(25)]
    expected = _brute_force_first(objects)
    if expected is None:
        parse_scene({"objects": objects})
    else:
        refused({"objects": objects}, f"object '{expected[0]}'", f"overlaps object '{expected[1]}'")
