"""The schema-3 scene sampler (SPEC 9.8): small things on tables, shelves, boxes, stacks and the
floor, with clutter; reproducible, always valid, within the robot's reach."""
import collections

import pytest

from drake_dcg.geometry import rects_overlap
from drake_dcg.scene.graspability import grasp_problems
from drake_dcg.scene.sampler import (ITEM_GAP_M, SamplerError, sample_manipulation_scene, sample_scene)
from drake_dcg.scene.schema import FLOOR, MANIPULATION_TYPES, parse_scene

ROBOTS = ("mobile_manipulator", "youbot")


def test_same_seed_same_scene():
    a = sample_manipulation_scene(5, n_items=4, n_clutter=3)
    assert a == sample_manipulation_scene(5, n_items=4, n_clutter=3)
    assert a != sample_manipulation_scene(6, n_items=4, n_clutter=3)


@pytest.mark.parametrize("robot", ROBOTS)
def test_every_sampled_scene_validates_and_stays_within_reach(robot):
    where = collections.Counter()
    for seed in range(25):
        s = sample_manipulation_scene(seed, robot=robot, n_surfaces=3, n_items=4, n_clutter=3, n_obstacles=2,
                                      stack_prob=0.5)
        assert parse_scene(s.to_dict(), "again") == s  # what a YAML file of it would hold
        for o in s.objects:
            if o.rests_on:
                where[(o.type, s.object(o.rests_on).type)] += 1
            else:
                where[(o.type, FLOOR)] += 1
            graspable_type = o.type == "block" or (robot == "mobile_manipulator" and o.type in ("cup", "can"))
            if graspable_type:  # items are graspable unless something was stacked on them
                assert {p.kind for p in grasp_problems(s, o.name)} <= {"occupied"}, (seed, o.name)
        tops = collections.defaultdict(list)
        for o in s.objects:
            tops[o.rests_on].append(o)
        for support, things in tops.items():
            if support is None:
                continue
            for i, a in enumerate(things):  # small things on one top leave room for the fingers
                for b in things[i + 1:]:
                    assert not rects_overlap(a.pose, a.size, b.pose, b.size, ITEM_GAP_M / 2 - 1e-3), (a.name, b.name)
    kinds = {k for k in where}
    for surface in ("table", "shelf", "box", FLOOR):
        assert ("block", surface) in kinds
        if robot == "mobile_manipulator":
            assert ("cup", surface) in kinds and ("can", surface) in kinds
    assert ("block", "block") in kinds  # stacks


def test_youbot_scenes_have_low_tops():
    for seed in range(10):
        s = sample_manipulation_scene(seed, robot="youbot", n_surfaces=3)
        assert all(o.top <= 0.45 for o in s.objects if o.type in ("table", "shelf", "box")), seed


def test_bad_parameters_are_refused():
    with pytest.raises(SamplerError, match="n_items"):
        sample_manipulation_scene(1, n_items=-1)
    with pytest.raises(SamplerError, match="surface_types: 'barrel'"):
        sample_manipulation_scene(1, surface_types=("barrel",))
    with pytest.raises(SamplerError, match="can grasp none"):
        sample_manipulation_scene(1, robot="youbot", item_types=("cup",))
    with pytest.raises(SamplerError, match="no room"):
        sample_manipulation_scene(1, n_surfaces=30, workspace=(-2, 2, -2, 2))


def test_earlier_sampler_leaves_schema3_types_out():
    for seed in range(10):
        s = sample_scene(seed, 12)
        assert not any(o.type in MANIPULATION_TYPES for o in s.objects)


def test_an_object_settling_in_simulation_is_at_rest_and_graspable():
    """SPEC 9.8's at rest is a speed up to 0.01 m/s: a block settling on a table in a running
    simulation (micrometres per second, read from the live plant) can still be picked up."""
    from dataclasses import replace

    from drake_dcg.scene.graspability import graspable_names
    from drake_dcg.scene.schema import load_scene

    scene = load_scene("tests/data/cases/scenes/m_kitchen.yaml")

    def with_speed(vx):
        objs = [replace(o, velocity=(vx, 0.0)) if o.name == "blue_block" else o for o in scene.objects]
        return replace(scene, objects=objs)

    settling = with_speed(3e-6)
    assert grasp_problems(settling, "blue_block") == ()
    assert "blue_block" in graspable_names(settling)
    moving = with_speed(0.2)
    assert [p.kind for p in grasp_problems(moving, "blue_block")] == ["moving"]
    assert "blue_block" not in graspable_names(moving)
