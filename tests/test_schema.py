"""Scene files: SPEC section 1 rules, each rejected with the file, object and field named."""
import pytest

from drake_dcg.lexicon import load_lexicon
from drake_dcg.resources import default_scene_path, scene_path
from drake_dcg.scene.schema import SceneError, load_scene, parse_scene

GOOD = {"robot": "mobile_manipulator", "robot_pose": [0, 0, 0],
        "objects": [{"name": "red_box", "type": "box", "color": "red", "pose": [2.0, 1.0, 0.0]}]}


def with_object(**fields):
    obj = {"name": "red_box", "type": "box", "color": "red", "pose": [2.0, 1.0, 0.0]}
    obj.update(fields)
    return {"robot": "mobile_manipulator", "objects": [obj]}


def test_default_scene_has_the_four_example_objects():
    scene = load_scene(default_scene_path())
    assert scene.names == ("red_box", "blue_crate", "green_box", "yellow_chair")
    assert scene.robot == "mobile_manipulator"


def test_defaults_fill_size_velocity_and_workspace():
    scene = parse_scene(GOOD, "s.yaml")
    o = scene.objects[0]
    assert o.size == (0.4, 0.4, 0.4) and o.velocity == (0.0, 0.0)
    assert scene.workspace == (-6.0, 6.0, -6.0, 6.0)
    chair = parse_scene(with_object(type="chair"), "s.yaml").objects[0]
    assert chair.size == (0.5, 0.5, 0.9)


@pytest.mark.parametrize("data, words", [
    ({**GOOD, "lights": True}, ["s.yaml", "unknown key 'lights'"]),
    (with_object(colour="red"), ["s.yaml", "object 'red_box'", "unknown key 'colour'"]),
    (with_object(type="spaceship"), ["object 'red_box'", "'type'", "spaceship"]),
    (with_object(color="pink"), ["object 'red_box'", "'color'", "pink"]),
    (with_object(size=[0.4, 0.0, 0.4]), ["object 'red_box'", "'size'", "positive"]),
    (with_object(size=[0.4, 0.4]), ["object 'red_box'", "'size'", "3 numbers"]),
    (with_object(pose=[1.0, 2.0]), ["object 'red_box'", "'pose'", "3 numbers"]),
    (with_object(velocity=[1.0]), ["object 'red_box'", "'velocity'"]),
    (with_object(name="Red Box"), ["'name'"]),
    (with_object(pose=[0.1, 0.0, 0.0]), ["object 'red_box'", "'pose'", "overlaps the robot"]),
    ({"robot": "r2d2", "objects": []}, ["'robot'", "r2d2"]),
    ({"robot_pose": [0, 0], "objects": []}, ["'robot_pose'"]),
])
def test_bad_scenes_name_file_object_and_field(data, words):
    with pytest.raises(SceneError) as e:
        parse_scene(data, "s.yaml")
    for w in words:
        assert w in str(e.value)


def test_duplicate_names_and_overlapping_objects_rejected():
    dup = {"objects": [{"name": "a", "type": "box", "pose": [2, 0, 0]}, {"name": "a", "type": "box", "pose": [4, 0, 0]}]}
    with pytest.raises(SceneError, match="duplicate name 'a'"):
        parse_scene(dup, "s.yaml")
    overlap = {"objects": [{"name": "a", "type": "box", "pose": [2, 0, 0]},
                           {"name": "b", "type": "table", "pose": [2.3, 0.2, 0.7]}]}
    with pytest.raises(SceneError, match="object 'b'.*overlaps object 'a'"):
        parse_scene(overlap, "s.yaml")


def test_rotated_objects_that_do_not_touch_are_accepted():
    ok = {"objects": [{"name": "a", "type": "pipe", "pose": [2, 0, 1.5708]},
                      {"name": "b", "type": "pipe", "pose": [2.3, 0, 1.5708]}]}
    assert len(parse_scene(ok, "s.yaml").objects) == 2


def test_missing_file_and_bad_yaml_are_named(tmp_path):
    with pytest.raises(SceneError, match="not found"):
        load_scene(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects: [\n  {name: a, type: box\n")
    with pytest.raises(SceneError, match=r"bad.yaml: not valid YAML at line"):
        load_scene(bad)


def test_a_type_added_to_the_lexicon_is_usable_in_scenes(tmp_path):
    extra = tmp_path / "lex.yaml"
    extra.write_text("types:\n  crane: {words: [crane, hoist], size: [1.0, 1.0, 2.0], shape: box}\n")
    lex = load_lexicon([extra])
    scene = parse_scene(with_object(type="crane", name="crane_1", pose=[3, 3, 0]), "s.yaml", lex)
    assert scene.objects[0].size == (1.0, 1.0, 2.0)
    with pytest.raises(SceneError, match="crane"):
        parse_scene(with_object(type="crane"), "s.yaml")


def test_shipped_scene_found_by_name():
    assert scene_path("default") == default_scene_path()
