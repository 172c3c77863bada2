"""The paper's baselines (HybridG3DCG, G3) beside the DCG: same API, factor counts of Table I."""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from drake_dcg.inference import DCG, AmbiguousReferenceError, load_model
from drake_dcg.inference.examples import example_from_tree, phrase_from_bracketed
from drake_dcg.inference.g3 import G3, CandidateTrajectory, endpoint_candidates
from drake_dcg.inference.hybrid import HybridG3DCG, set_values
from drake_dcg.inference.space import SpaceConfig
from drake_dcg.resources import default_scene_path
from drake_dcg.scene.schema import load_scene, parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.world import WorldModel

SCENE = load_scene(default_scene_path())
WORLD = WorldModel.from_scene(SCENE)
CONJ = ("(S (VP (VB move) (PP (IN near) (NP (NP (DT the) (JJ red) (NN box)) (CC and) "
        "(NP (DT the) (JJ blue) (NN crate))))))")


def prox(x, parent="base", window="terminal", expr="active"):
    return C("proximity", parent, x, window, expr)


# A training scene where objects stand in pairs close enough to be near both at once.
TRAIN_SCENE = parse_scene({"objects": [
    {"name": "red_crate", "type": "box", "color": "red", "pose": [2.0, 2.0, 0.0]},
    {"name": "green_crate", "type": "box", "color": "green", "pose": [2.0, 3.0, 0.0]},
    {"name": "white_chair", "type": "chair", "color": "white", "pose": [-2.0, 2.5, 0.0]},
    {"name": "blue_box", "type": "box", "color": "blue", "pose": [-2.0, 1.5, 0.0]},
]}, "test scene")


def near_set() -> list:
    s = SCENE
    t = TRAIN_SCENE
    return [
        example_from_tree(
            "near-two-c", t,
            "(S (VP (VB go) (PP (IN near) (NP (NP (DT the) (JJ red) (NN box)) (CC and) (NP (DT the) (JJ green) (NN crate))))))",
            [[prox("red_crate"), prox("green_crate")], [("near", "red_crate"), ("near", "green_crate")],
             ["red_crate", "green_crate"], ["red_crate"], ["green_crate"]]),
        example_from_tree(
            "near-two-d", t,
            "(S (VP (VB move) (PP (TO to) (NP (NP (DT the) (NN chair)) (CC and) (NP (DT the) (JJ blue) (NN box))))))",
            [[prox("white_chair"), prox("blue_box")], [("near", "white_chair"), ("near", "blue_box")],
             ["white_chair", "blue_box"], ["white_chair"], ["blue_box"]]),
        example_from_tree("go-blue", t, "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ blue) (NN box)))))",
                          [[prox("blue_box")], [("near", "blue_box")], ["blue_box"]]),
        example_from_tree("go-red", s, "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ red) (NN box)))))",
                          [[prox("red_box")], [("near", "red_box")], ["red_box"]]),
        example_from_tree("move-chair", s, "(S (VP (VB move) (PP (IN near) (NP (DT the) (NN chair)))))",
                          [[prox("yellow_chair")], [("near", "yellow_chair")], ["yellow_chair"]]),
        example_from_tree("go-green", s, "(S (VP (VB drive) (PP (TO to) (NP (DT the) (JJ green) (NN box)))))",
                          [[prox("green_box")], [("near", "green_box")], ["green_box"]]),
        example_from_tree(
            "near-two", s,
            "(S (VP (VB drive) (PP (IN near) (NP (NP (DT the) (JJ green) (NN box)) (CC and) (NP (DT the) (NN chair))))))",
            [[prox("green_box"), prox("yellow_chair")], [("near", "green_box"), ("near", "yellow_chair")],
             ["green_box", "yellow_chair"], ["green_box"], ["yellow_chair"]]),
        example_from_tree(
            "near-two-b", s,
            "(S (VP (VB go) (PP (IN near) (NP (NP (DT the) (JJ blue) (NN crate)) (CC and) (NP (DT the) (JJ green) (NN box))))))",
            [[prox("blue_crate"), prox("green_box")], [("near", "blue_crate"), ("near", "green_box")],
             ["blue_crate", "green_box"], ["blue_crate"], ["green_box"]]),
        example_from_tree("face-chair", s, "(S (VP (VB face) (NP (DT the) (JJ yellow) (NN chair))))",
                          [[C("orientation", "base", "yellow_chair")], ["yellow_chair"]]),
    ]


def paper_trajectories(world: WorldModel) -> list[CandidateTrajectory]:
    """The power set of base-proximity goals, each ending at the mean of its objects' near points."""
    out = []
    names = world.names
    for r in range(len(names) + 1):
        for subset in itertools.combinations(names, r):
            pts = [world.object(n).center + np.array([-0.5, 0.0]) for n in subset] or [np.zeros(2)]
            p = np.mean(pts, axis=0)
            out.append(CandidateTrajectory(frozenset(prox(n) for n in subset), (p[0], p[1], 0.0), (p[0], p[1], 0.9)))
    return out


@pytest.mark.parametrize("cls", [DCG, HybridG3DCG, G3])
def test_all_models_ground_the_conjunction(cls, tmp_path):
    model = cls(beam_width=2, l2=0.5).fit(near_set())
    g = model.ground("move near the red box and the blue crate", WORLD, parses=[phrase_from_bracketed(CONJ)])
    if cls is G3:
        # G3 sees only where a stand-in trajectory ends: "right of the red box" ends near both objects
        # too, so with six training sentences it may take either; it must still be a base goal at the box
        assert prox("red_box") in g.explicit
    else:
        assert set(g.explicit) == {prox("red_box"), prox("blue_crate")}
    assert len([c for c in g.constraint_set if c.is_implicit_collision]) == 4
    assert g.model == cls.kind
    back = load_model(model.save(tmp_path / cls.kind))
    assert type(back) is cls
    assert back.ground("x", WORLD, parses=[phrase_from_bracketed(CONJ)]).constraints == g.constraints


def test_table_one_factor_counts_on_the_paper_space():
    """'move near the red box and the blue crate', four objects: phrases in bottom-up order
    (NP red box, NP blue crate, NP conjunction, PP, VP)."""
    space = SpaceConfig.paper()
    counts = {}
    for cls, kw in ((DCG, {}), (HybridG3DCG, {}), (G3, {"trajectory_candidates": paper_trajectories})):
        model = cls(space=space, **kw).fit(near_set())  # default beam: counts are per evaluation
        g = model.ground("x", WORLD, parses=[phrase_from_bracketed(CONJ)])
        assert set(g.explicit) == {prox("red_box"), prox("blue_crate")}, cls
        counts[cls.kind] = g.factor_evaluations
    assert counts["dcg"] == (8, 8, 8, 8, 12)
    assert counts["hybrid"] == (16, 16, 16, 16, 12)
    assert counts["g3"] == (16, 16, 16, 16, 16)


def test_hybrid_refuses_ambiguous_reference_like_the_dcg():
    model = HybridG3DCG().fit(near_set())
    with pytest.raises(AmbiguousReferenceError):
        model.ground("go to the box", WORLD,
                     parses=[phrase_from_bracketed("(S (VP (VB go) (PP (TO to) (NP (DT the) (NN box)))))")])


def test_set_values_power_set_and_singletons():
    assert set_values(3, 6, 1).shape == (8, 3)
    m = set_values(10, 6, 2)
    assert m.shape == (1 + 10 + 45, 10) and m.sum(axis=1).max() == 2


def test_endpoint_stand_in_realises_its_constraints():
    """Single-goal stand-in endpoints satisfy the base constraints they were planned for."""
    cands = endpoint_candidates(WORLD)
    assert len({c.constraints for c in cands}) == len(cands)
    for c in cands:
        if len(c.constraints) != 1:
            continue
        (k,) = c.constraints
        o = WORLD.object(k.child)
        d = o.footprint_distance(c.base_pose[:2])
        if (k.relation, k.parent, k.window, k.expression) == ("proximity", "base", "terminal", "active"):
            assert d <= 0.8
        if (k.relation, k.parent, k.window, k.expression) == ("proximity", "base", "terminal", "inverted"):
            assert d >= 2.0
        if (k.relation, k.parent) == ("contact", "gripper"):
            assert k.child in c.touched
        if (k.relation, k.parent) == ("contact", "robot"):
            assert k.child in c.no_touch and not c.touched
