"""Large scenes: the spatial index, the relevance pruning and its safety net (issue 15).

Properties over random scenes and instructions (hypothesis, kept small): the
index answers what scanning every object answers; pruning never drops an
object the instruction names or that a motion toward the goal could hit; the
final dense check still catches a far object on the route.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drake_dcg import geometry, spatial
from drake_dcg.features import WorldFeatures
from drake_dcg.scene.sampler import LARGE_TARGETS, SamplerError, sample_large_scene, sample_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

RELATIONS = ("near", "far", "front", "back", "left", "right")
FAST = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _world(seed: int, n: int, moving: int = 0) -> WorldModel:
    return WorldModel.from_scene(sample_scene(seed, n, n_moving=min(moving, n)))


# -- spatial index ---------------------------------------------------------------------------

@FAST
@given(seed=st.integers(0, 10_000), n=st.integers(1, 14))
def test_region_table_matches_every_pair(seed, n):
    world = _world(seed, n)
    table = WorldFeatures.from_world(world, RELATIONS).regions
    for r, rel in enumerate(RELATIONS):
        for j, landmark in enumerate(world.names):
            expected = [s != landmark and world.relation_between(rel, s, landmark) for s in world.names]
            assert table[r, :, j].tolist() == expected, (rel, landmark)


@FAST
@given(seed=st.integers(0, 10_000), n=st.integers(0, 12), distance=st.floats(0.0, 2.0))
def test_points_near_footprints_matches_brute_force(seed, n, distance):
    world = _world(seed, n)
    rng = np.random.default_rng(seed)
    P = rng.uniform(-6, 6, size=(300, 2))
    expected = np.zeros(len(P), bool)
    expected_strict = np.zeros(len(P), bool)
    for o in world.objects:
        d = geometry.rect_distance(P, o.pose, o.size)
        expected |= d <= distance
        expected_strict |= d < distance
    np.testing.assert_array_equal(spatial.points_near_footprints(P, world.objects, distance), expected)
    np.testing.assert_array_equal(spatial.points_near_footprints(P, world.objects, distance, inclusive=False),
                                  expected_strict)


@FAST
@given(seed=st.integers(0, 10_000), n=st.integers(2, 14), distance=st.floats(0.0, 3.0))
def test_candidate_pairs_hold_every_near_pair(seed, n, distance):
    world = _world(seed, n)
    index = spatial.FootprintIndex(world.objects)
    found = {tuple(p) for p in index.candidate_pairs(distance).tolist()}
    for i, a in enumerate(world.objects):
        for j in range(i + 1, n):
            b = world.objects[j]
            # a footprint-to-footprint distance below `distance` means a corner within it
            corners = geometry.rect_corners(b.pose, b.size)
            if min(geometry.rect_distance(corners, a.pose, a.size)) <= distance:
                assert (i, j) in found


# -- relevance ---------------------------------------------------------------------------------

def _instruction(world: WorldModel, draw) -> list[Constraint]:
    """A random constraint set over the world's objects, with the implicit collision constraints."""
    names = list(world.names)
    k = draw(st.integers(1, min(3, len(names))))
    picked = draw(st.permutations(names))[:k]
    cs = []
    for name in picked:
        rel, expr = draw(st.sampled_from([("proximity", "active"), ("proximity", "inverted"),
                                          ("orientation", "active"), ("half_plane_x", "active")]))
        cs.append(Constraint(rel, "base", name, "terminal", expr))
    cs += [Constraint("contact", "robot", n, "path", "inverted") for n in names]
    return cs


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data(), seed=st.integers(0, 10_000), n=st.integers(1, 14), moving=st.integers(0, 3))
def test_pruning_keeps_named_objects_and_everything_a_motion_to_the_goal_could_hit(data, seed, n, moving):
    from drake_dcg.planning import prediction, relevance

    world = _world(seed, n, moving)
    cs = _instruction(world, data.draw)
    radius = 0.6
    keep = relevance.relevant_objects(world, cs, robot_radius=radius)
    named = {c.child for c in cs if not c.is_implicit_collision}
    assert named <= keep
    start = np.array(world.robot_pose[:2])
    rng = np.random.default_rng(seed)
    targets = [c for c in cs if not c.is_implicit_collision and c.relation == "proximity" and c.expression == "active"]
    for c in targets:
        t = world.object(c.child)
        # goal points: anywhere the base may end for this relation (within its bound of the footprint)
        ang = rng.uniform(-math.pi, math.pi, 20)
        reach = spatial.half_diagonal(t.size) + c.bound * rng.uniform(0, 1, 20)
        goals = np.array(t.pose[:2]) + np.stack([np.cos(ang), np.sin(ang)], -1) * reach[:, None]
        for g in goals:
            S = np.linspace(start, g, 60)
            for o in world.objects:
                if o.name in prediction.moving_names(world):
                    continue
                if geometry.rect_distance(S, o.pose, o.size).min() <= radius:
                    assert o.name in keep, f"{o.name} lies on the way to {c.child} but was pruned"
    # moving objects crossing the start's neighbourhood within their sweep are kept
    for name in prediction.moving_names(world):
        o = world.object(name)
        sweep = np.array([prediction.predict_pose(world, name, t)[:2] for t in np.linspace(0, 10, 50)])
        if np.linalg.norm(sweep - start, axis=1).min() - spatial.half_diagonal(o.size) <= radius:
            assert name in keep


def test_large_scene_is_valid_and_targets_unique():
    scene = sample_large_scene(3, 60)
    assert len(scene.objects) == 60
    world = WorldModel.from_scene(scene)
    for color, otype, _ in LARGE_TARGETS:
        assert sum(o.color == color and o.type == otype for o in world.objects) == 1
    assert sample_large_scene(3, 60) == scene
    with pytest.raises(SamplerError):
        sample_large_scene(0, 1)


def test_relevance_prunes_a_large_scene_to_the_corridor():
    from drake_dcg.planning import relevance

    world = WorldModel.from_scene(sample_large_scene(0, 300))
    cs = [Constraint("proximity", "base", "red_box", "terminal", "active"),
          Constraint("proximity", "base", "blue_barrel", "terminal", "active")]
    cs += [Constraint("contact", "robot", n, "path", "inverted") for n in world.names]
    keep = relevance.relevant_objects(world, cs, robot_radius=0.7)
    assert {"red_box", "blue_barrel"} <= keep
    assert len(keep) < 0.25 * len(world.names)


# -- the dense check still proves the motion against every object --------------------------------

@pytest.mark.slow
def test_dense_check_catches_a_far_object_on_the_route(monkeypatch):
    """An object the pruning wrongly dropped, standing on the route: the dense check (every object,
    broadphase) reports the collision, and plan() never returns a motion through it."""
    from drake_dcg.planning import planner, relevance
    from drake_dcg.scene.schema import parse_scene

    scene = parse_scene({"robot_pose": [0, 0, 0], "workspace": [-3, 6, -3, 3], "objects": [
        {"name": "red_box", "type": "box", "color": "red", "pose": [4.0, 0.0, 0.0]},
        {"name": "blue_barrel", "type": "barrel", "color": "blue", "pose": [2.0, 0.0, 0.0]}]})
    world = WorldModel.from_scene(scene)
    cs = [Constraint("proximity", "base", "red_box", "terminal", "active")]
    cs += [Constraint("contact", "robot", n, "path", "inverted") for n in world.names]
    monkeypatch.setattr(relevance, "relevant_objects", lambda world, constraints, **kw: {"red_box"})
    prob = planner._Problem(world, cs, 0.0, planner.PlannerOptions(), None)
    assert prob.relevant == {"red_box"}
    # a straight motion through the barrel
    from pydrake.math import BsplineBasis, KnotVectorType
    from pydrake.trajectories import BsplineTrajectory

    q1 = prob.q0.copy()
    q1[prob.bm.ix] += 3.2
    basis = BsplineBasis(4, 6, KnotVectorType.kClampedUniform, 0.0, 4.0)
    traj = BsplineTrajectory(basis, [c.reshape(-1, 1) for c in np.linspace(prob.q0, q1, 6)])
    check = planner.dense_check(prob, traj)
    hit = Constraint("contact", "robot", "blue_barrel", "path", "inverted").describe()
    assert check[hit][1] is False and check[hit][0] < 0
    result = planner.plan(world, cs)
    if result.success:
        assert result.check[hit] >= 0


# -- grounding: the symbol space pruned by the phrase's words ----------------------------------

@pytest.fixture(scope="module")
def shipped_model():
    from drake_dcg.inference import load_model
    from drake_dcg.resources import default_model_dir

    return load_model(default_model_dir())


TEMPLATES = ("go to the {0}", "move near the {0} and the {1}", "go to the left of the {0}",
             "touch the {0}", "go near the {0} while staying away from the {1}", "face the {0}")


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                   HealthCheck.function_scoped_fixture])
@given(data=st.data(), seed=st.integers(0, 10_000), n=st.integers(2, 10))
def test_pruning_keeps_named_objects_and_changes_no_grounding(shipped_model, data, seed, n):
    from drake_dcg import features as F
    from drake_dcg.inference import pruning
    from drake_dcg.inference.space import SymbolSpace
    from drake_dcg.lexicon import load_lexicon

    lex = load_lexicon()
    world = WorldModel.from_scene(sample_scene(seed, n))
    a, b = data.draw(st.permutations(world.objects))[:2]
    say = lambda o: f"{o.color} {data.draw(st.sampled_from(lex.types[o.type].words))}"
    instruction = data.draw(st.sampled_from(TEMPLATES)).format(say(a), say(b))
    # the NP naming `a` keeps it among its candidates
    space = SymbolSpace.from_world(world)
    wf = F.WorldFeatures.from_world(world, space.config.region_relations)
    info = F.PhraseInfo(0, None, "NP", "NP", noun_type=a.type, colors=(a.color,))
    ctx = (np.zeros(len(space.objects), bool), set(), np.zeros(len(space.variables), np.int64), False)
    keep = pruning.candidate_rows(info, ctx, space, wf)
    assert keep is not None and keep[world.names.index(a.name)]
    results = []
    for prune in (False, True):
        shipped_model.prune = prune
        try:
            results.append(shipped_model.ground(instruction, world).constraint_set)
        except ValueError as e:
            results.append(type(e).__name__)
    shipped_model.prune = True
    assert results[0] == results[1], instruction


def test_vectorised_collision_verdict_matches_the_per_sample_measure():
    from types import SimpleNamespace

    from drake_dcg.planning import relations as rel, relevance

    rng = np.random.default_rng(0)
    c = Constraint("contact", "robot", "red_box", "path", "inverted")
    obj = WorldModel.from_scene(sample_scene(0, 1)).objects[0]
    for d in (rng.uniform(-0.1, 1.0, 40), np.array([0.5, np.nan, -0.2]), np.array([0.3, 0.01, 0.02])):
        rec = SimpleNamespace(t=np.arange(len(d)) * 0.1, robot_distance={"red_box": d})
        worst, at = math.inf, 0.0
        for k, dk in enumerate(d):
            m = rel.spec_margin(c, base=(0, 0, 0), gripper=(0, 0, 0), obj=obj, robot_distance=float(dk))
            if math.isnan(m):
                worst, at = m, rec.t[k]
                break
            if m < worst:
                worst, at = m, rec.t[k]
        got = relevance.worst_collision_margin(rec, c)
        assert (math.isnan(got[0]) and math.isnan(worst)) or got[0] == pytest.approx(worst)
        assert got[1] == pytest.approx(at)


@pytest.mark.parametrize("robot", ["mobile_manipulator", "youbot"])
def test_objects_left_out_of_the_simulation_are_beyond_the_recorded_cap(robot):
    """anchored_for_simulation leaves out objects farther than SIM_FREE_MARGIN_M from every base
    position; the recording then reports DISTANCE_CAP_M for them, which must be a lower bound: the
    robot's geometry (any joint position) reaches less than the margin minus the cap from its base."""
    from drake_dcg.planning import relevance
    from drake_dcg.scene.build import build_planning_plant

    pp = build_planning_plant(robot, [])
    plant, ctx = pp.plant, pp.plant_context
    inspector = pp.scene_graph.model_inspector()
    geoms = pp.robot_geometries()
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    lo, hi = np.maximum(lo, -math.pi), np.minimum(hi, math.pi)
    base = plant.GetFrameByName("base", pp.robot_instance)
    reach = 0.0
    for q in np.random.default_rng(0).uniform(lo, hi, size=(200, len(lo))):
        plant.SetPositions(ctx, q)
        b = base.CalcPoseInWorld(ctx).translation()[:2]
        for g in geoms:
            X = plant.CalcRelativeTransform(ctx, plant.world_frame(),
                                            plant.GetBodyFromFrameId(inspector.GetFrameId(g)).body_frame())
            p = (X @ inspector.GetPoseInFrame(g)).translation()[:2]
            reach = max(reach, float(np.linalg.norm(p - b)) + relevance._bounding_radius(inspector.GetShape(g)))
    assert reach + relevance.DISTANCE_CAP_M < relevance.SIM_FREE_MARGIN_M, reach


def test_objects_outside_the_planning_plant_get_a_lower_bound_of_their_distance():
    """OutsidePlant's bound (footprint distance from the base minus the robot's reach) never exceeds
    the distance Drake measures with every object in the plant."""
    from drake_dcg.planning import relations as rel, relevance
    from drake_dcg.scene.build import build_planning_plant

    world = _world(5, 8)
    pp = build_planning_plant(world.robot, world.objects, world.robot_pose)
    gi = rel.GeometryIndex.from_plant(pp.plant, pp.robot_instance, pp.object_instances)
    ctx = pp.diagram.CreateDefaultContext()
    rel.filter_robot_pairs(pp.scene_graph, pp.scene_graph.GetMyMutableContextFromRoot(ctx), gi,
                           keep_objects=set(gi.objects))
    pc = pp.plant.GetMyMutableContextFromRoot(ctx)
    outside = relevance.OutsidePlant(world, in_plant=[])
    base = pp.plant.GetFrameByName("base", pp.robot_instance)
    lo, hi = pp.plant.GetPositionLowerLimits(), pp.plant.GetPositionUpperLimits()
    lo, hi = np.maximum(lo, -6.0), np.minimum(hi, 6.0)
    checked = 0
    for q in np.random.default_rng(1).uniform(lo, hi, size=(40, len(lo))):
        pp.plant.SetPositions(pc, q)
        qo = pp.plant.get_geometry_query_input_port().Eval(pc)
        true = relevance.robot_object_distances(qo, gi, gi.objects, cap=10.0)
        for name, (bound, _) in outside.distances(base.CalcPoseInWorld(pc).translation()[:2]).items():
            assert bound <= true[name][0] + 1e-9, name
            checked += 1
    assert checked > 0
