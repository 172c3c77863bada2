"""Scene schema 3 (SPEC 9.8, 9.2): rests_on, stacks, masses, new types, reserved names.

Each rule is refused naming the file, the object and the field; scenes of
earlier schemas load as before.
"""
import glob

import pytest

from drake_dcg.scene.schema import (DEFAULT_MASSES, FLOOR, SceneError, default_mass, load_scene, parse_scene)


def table(name="table", pose=(2.0, 0.0, 0.0), **extra):
    return {"name": name, "type": "table", "pose": list(pose), **extra}


def scene_of(*objects):
    return {"robot": "mobile_manipulator", "robot_pose": [0, 0, 0], "objects": list(objects)}


def refused(data, *words):
    with pytest.raises(SceneError) as e:
        parse_scene(data, "s.yaml")
    for w in words:
        assert w in str(e.value), (w, str(e.value))
    return str(e.value)


def test_new_types_have_spec_sizes_and_masses():
    data = scene_of(table(),
                    {"name": "b", "type": "block", "pose": [2.0, 0.3, 0], "rests_on": "table"},
                    {"name": "c", "type": "cup", "pose": [2.0, 0.0, 0], "rests_on": "table"},
                    {"name": "k", "type": "can", "pose": [2.0, -0.3, 0], "rests_on": "table"},
                    {"name": "s", "type": "shelf", "pose": [-2.0, 0.0, 0]})
    s = parse_scene(data, "s.yaml")
    assert s.object("b").size == (0.05, 0.05, 0.05) and s.object("b").mass == 0.1
    assert s.object("c").size == (0.08, 0.08, 0.10) and s.object("c").mass == 0.2
    assert s.object("k").size == (0.066, 0.066, 0.12) and s.object("k").mass == 0.35
    assert s.object("s").size == (0.4, 1.0, 0.7) and s.object("s").is_surface and s.object("s").top == 0.7
    assert DEFAULT_MASSES == {"block": 0.1, "cup": 0.2, "can": 0.35, "bottle": 0.5, "hammer": 0.6, "pipe": 1.0}


def test_default_mass_of_other_types_is_furniture_density_clamped():
    assert default_mass("box", (0.4, 0.4, 0.4)) == pytest.approx(12.8)
    assert default_mass("cone", (0.1, 0.1, 0.1)) == 1.0  # clamped up
    assert default_mass("fridge", (0.7, 0.7, 1.8)) == 20.0  # clamped down
    assert default_mass("bottle", (0.1, 0.1, 0.3)) == 0.5  # SPEC's table wins


def test_given_mass_is_kept_and_bad_masses_refused():
    s = parse_scene(scene_of({"name": "red_box", "type": "box", "pose": [2, 0, 0], "mass": 0.25}), "s.yaml")
    assert s.object("red_box").mass == 0.25
    refused(scene_of({"name": "red_box", "type": "box", "pose": [2, 0, 0], "mass": -1}),
            "s.yaml", "object 'red_box'", "'mass'", "positive")
    refused(scene_of({"name": "red_box", "type": "box", "pose": [2, 0, 0], "mass": "heavy"}),
            "s.yaml", "object 'red_box'", "'mass'")


def test_resting_object_stands_on_the_supports_top_and_stacks_add_up():
    data = scene_of(table(),
                    {"name": "crate", "type": "box", "size": [0.3, 0.3, 0.2], "pose": [2.0, 0.2, 0.3],
                     "rests_on": "table"},
                    {"name": "b1", "type": "block", "pose": [2.0, 0.2, 0], "rests_on": "crate"},
                    {"name": "b2", "type": "block", "pose": [2.0, 0.2, 0.0], "rests_on": "b1"},
                    {"name": "cup", "type": "cup", "pose": [2.1, -0.4, 0], "rests_on": "table"})
    s = parse_scene(data, "s.yaml")
    assert s.object("table").z == 0.0
    assert s.object("crate").z == pytest.approx(0.75)
    assert s.object("b1").z == pytest.approx(0.95)
    assert s.object("b2").z == pytest.approx(1.0) and s.object("b2").top == pytest.approx(1.05)
    assert s.object("crate").pose == (2.0, 0.2, 0.3)  # x, y, yaw stay in the world frame
    assert s.resting_on("table") == ("crate", "cup")
    assert s.resting_on("b1") == ("b2",)
    assert s.support_of("b2") == "b1" and s.support_of("table") == FLOOR
    assert "table" in s.resting_on(FLOOR) and "b1" not in s.resting_on(FLOOR)
    assert s.surface_top(FLOOR) == 0.0 and s.surface_top("crate") == pytest.approx(0.95)


def test_rests_on_floor_is_the_ground():
    s = parse_scene(scene_of({"name": "b", "type": "block", "pose": [1.5, 0, 0], "rests_on": "floor"}), "s.yaml")
    assert s.object("b").rests_on is None and s.object("b").z == 0.0


def test_resting_on_an_unknown_object_is_refused():
    refused(scene_of(table(), {"name": "cup", "type": "cup", "pose": [2, 0, 0], "rests_on": "tabel"}),
            "s.yaml", "object 'cup'", "'rests_on'", "no object named 'tabel'")


def test_resting_on_a_non_surface_is_refused():
    refused(scene_of({"name": "barrel", "type": "barrel", "pose": [2, 0, 0]},
                     {"name": "cup", "type": "cup", "pose": [2, 0, 0], "rests_on": "barrel"}),
            "s.yaml", "object 'cup'", "'rests_on'", "'barrel' is a barrel, not a surface")


def test_footprint_outside_the_top_is_refused_naming_both():
    refused(scene_of(table(), {"name": "cup", "type": "cup", "pose": [2.0, 0.58, 0], "rests_on": "table"}),
            "s.yaml", "object 'cup'", "'pose'", "outside the top of 'table'", "'rests_on'")
    # the support's own yaw counts: a long pipe along a table rotated 90 degrees
    ok = scene_of(table(pose=(2.0, 0.0, 1.5708)), {"name": "pipe", "type": "pipe", "size": [1.0, 0.1, 0.1],
                                                    "pose": [2.0, 0.0, 0.0], "rests_on": "table"})
    parse_scene(ok, "s.yaml")
    bad = scene_of(table(pose=(2.0, 0.0, 1.5708)), {"name": "pipe", "type": "pipe", "size": [1.0, 0.1, 0.1],
                                                     "pose": [2.0, 0.0, 1.5708], "rests_on": "table"})
    refused(bad, "object 'pipe'", "outside the top of 'table'")


def test_a_cycle_of_rests_on_is_refused():
    refused(scene_of({"name": "a", "type": "box", "pose": [2, 0, 0], "rests_on": "b"},
                     {"name": "b", "type": "box", "pose": [2, 0, 0], "rests_on": "a"}),
            "s.yaml", "object 'a'", "'rests_on'", "cycle", "a rests on b rests on a")
    refused(scene_of({"name": "a", "type": "box", "pose": [2, 0, 0], "rests_on": "a"}),
            "object 'a'", "'rests_on'", "cycle")


@pytest.mark.parametrize("name, meaning", [("start", "start position"), ("floor", "the ground")])
def test_reserved_names_are_refused(name, meaning):
    refused(scene_of({"name": name, "type": "box", "pose": [2, 0, 0]}),
            "s.yaml", f"object '{name}'", "'name'", "reserved", meaning)


def test_rests_on_must_be_a_name_and_moving_objects_do_not_rest():
    refused(scene_of(table(), {"name": "cup", "type": "cup", "pose": [2, 0, 0], "rests_on": ["table"]}),
            "object 'cup'", "'rests_on'", "name of an object")
    refused(scene_of(table(), {"name": "cup", "type": "cup", "pose": [2, 0, 0], "rests_on": "table",
                               "velocity": [0.2, 0]}), "object 'cup'", "'rests_on'", "moving")
    refused(scene_of({"name": "box", "type": "box", "pose": [2, 0, 0], "velocity": [0.2, 0]},
                     {"name": "cup", "type": "cup", "pose": [2, 0, 0], "rests_on": "box"}),
            "object 'cup'", "'rests_on'", "moves")


def test_two_objects_on_one_top_still_may_not_overlap():
    refused(scene_of(table(), {"name": "c1", "type": "cup", "pose": [2.0, 0.0, 0], "rests_on": "table"},
                     {"name": "c2", "type": "cup", "pose": [2.03, 0.0, 0], "rests_on": "table"}),
            "object 'c2'", "overlaps object 'c1'")
    # under a table top (on the floor) is still inside the table's footprint and height
    refused(scene_of(table(), {"name": "c1", "type": "cup", "pose": [2.0, 0.0, 0]}), "overlaps object")


def test_scene_dict_round_trips_rests_on_and_mass():
    data = scene_of(table(), {"name": "cup", "type": "cup", "pose": [2.0, 0.1, 0], "rests_on": "table",
                              "mass": 0.3})
    s = parse_scene(data, "s.yaml")
    again = parse_scene(s.to_dict(), "again")
    assert again.objects == s.objects


def test_kitchen_case_scene_loads():
    s = load_scene("tests/data/cases/scenes/m_kitchen.yaml")
    assert s.support_of("red_cup") == "wood_table" and s.object("red_cup").z == pytest.approx(0.75)
    assert s.object("yellow_block").z == 0.0 and s.object("green_can").mass == 0.35


def test_every_earlier_scene_loads_unchanged():
    files = sorted(glob.glob("drake_dcg/data/scenes/*.yaml") + glob.glob("sdf/scenes/*.yaml")
                   + glob.glob("tests/data/**/*.yaml", recursive=True))
    earlier = [f for f in files if "rests_on" not in open(f).read()]
    assert len(earlier) > 20
    for f in earlier:
        s = load_scene(f)
        assert all(o.z == 0.0 and o.rests_on is None for o in s.objects), f
