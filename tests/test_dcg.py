"""DCG grounding: training on tiny hand-written example sets, inference, save/load."""
from __future__ import annotations

import json

import pytest

from drake_dcg.inference import (DCG, AmbiguousReferenceError, ModelFormatError, NoReferentError, load_model)
from drake_dcg.inference.examples import Example, example_from_tree, phrase_from_bracketed
from drake_dcg.resources import default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import with_implicit_constraints
from drake_dcg.world import WorldModel

SCENE = load_scene(default_scene_path())  # red_box, blue_crate, green_box, yellow_chair
WORLD = WorldModel.from_scene(SCENE)


def prox(x, parent="base", window="terminal", expr="active"):
    return C("proximity", parent, x, window, expr)


def tree(text):
    return [phrase_from_bracketed(text)]


def training_set() -> list[Example]:
    s = SCENE
    return [
        example_from_tree("go-red", s, "(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ red) (NN box)))))",
                          [[prox("red_box")], [("near", "red_box")], ["red_box"]]),
        example_from_tree("approach-blue", s, "(S (VP (VB approach) (NP (DT the) (JJ blue) (NN crate))))",
                          [[prox("blue_crate")], ["blue_crate"]]),
        example_from_tree("move-chair", s, "(S (VP (VB move) (PP (IN near) (NP (DT the) (NN chair)))))",
                          [[prox("yellow_chair")], [("near", "yellow_chair")], ["yellow_chair"]]),
        example_from_tree(
            "near-two", s,
            "(S (VP (VB drive) (PP (IN near) (NP (NP (DT the) (JJ green) (NN box)) (CC and) (NP (DT the) (NN chair))))))",
            [[prox("green_box"), prox("yellow_chair")], [("near", "green_box"), ("near", "yellow_chair")],
             ["green_box", "yellow_chair"], ["green_box"], ["yellow_chair"]]),
        example_from_tree("face-chair", s, "(S (VP (VB face) (NP (DT the) (JJ yellow) (NN chair))))",
                          [[C("orientation", "base", "yellow_chair")], ["yellow_chair"]]),
        example_from_tree("touch-green", s, "(S (VP (VB touch) (NP (DT the) (JJ green) (NN box))))",
                          [[C("contact", "gripper", "green_box")], ["green_box"]]),
        example_from_tree("away-red", s, "(S (VP (VB go) (PP (RB away) (IN from) (NP (DT the) (JJ red) (NN box)))))",
                          [[prox("red_box", expr="inverted")], [("far", "red_box")], ["red_box"]]),
        example_from_tree(
            "left-chair", s,
            "(S (VP (VB go) (PP (TO to) (DT the) (NN left) (IN of) (NP (DT the) (NN chair)))))",
            [[prox("yellow_chair"), C("half_plane_y", "base", "yellow_chair")], [("left", "yellow_chair")],
             ["yellow_chair"]]),
        example_from_tree(
            "gripper-blue", s,
            "(S (VP (VB put) (NP (PRP$ your) (NN gripper)) (PP (IN near) (NP (DT the) (JJ blue) (NN crate)))))",
            [[prox("blue_crate", parent="gripper")], ["gripper"], [("near", "blue_crate")], ["blue_crate"]]),
        example_from_tree(
            "while-away", s,
            "(S (VP (VB go) (PP (TO to) (NP (DT the) (NN chair))) (SBAR (IN while) (VP (VBG staying) "
            "(PP (RB away) (IN from) (NP (DT the) (JJ red) (NN box)))))))",
            [[prox("yellow_chair"), prox("red_box", window="path", expr="inverted")], [("near", "yellow_chair")],
             ["yellow_chair"], [prox("red_box", window="path", expr="inverted")], [("far", "red_box")],
             ["red_box"]]),
    ]


@pytest.fixture(scope="module")
def model() -> DCG:
    return DCG(beam_width=4, l2=0.5).fit(training_set())


def test_new_combination_of_verb_and_object(model):
    g = model.ground("approach the red box", WORLD, parses=tree("(S (VP (VB approach) (NP (DT the) (JJ red) (NN box))))"))
    assert set(g.explicit) == {prox("red_box")}
    assert g.constraint_set == set(with_implicit_constraints([prox("red_box")], WORLD.names))


def test_conjunction_in_default_scene(model):
    text = ("(S (VP (VB move) (PP (IN near) (NP (NP (DT the) (JJ red) (NN box)) (CC and) "
            "(NP (DT the) (JJ blue) (NN crate))))))")
    g = model.ground("move near the red box and the blue crate", WORLD, parses=tree(text))
    expected = {prox("red_box"), prox("blue_crate")} | {C("contact", "robot", n, "path", "inverted")
                                                        for n in WORLD.names}
    assert g.constraint_set == expected
    conj = [p for p in g.phrases if p.text == "the red box and the blue crate"][0]
    assert {o.name for o, _ in conj.symbols} == {"red_box", "blue_crate"}
    implicit = [p for c, p in g.constraints if c.is_implicit_collision]
    assert len(implicit) == 4 and all(p == 1.0 for p in implicit)
    assert all(0.5 < p <= 1.0 for c, p in g.constraints)
    assert len(g.factor_evaluations) == 5 and all(n > 0 for n in g.factor_evaluations)


def test_ambiguous_reference_is_not_guessed(model):
    with pytest.raises(AmbiguousReferenceError) as e:
        model.ground("go to the box", WORLD, parses=tree("(S (VP (VB go) (PP (TO to) (NP (DT the) (NN box)))))"))
    assert "the box" in str(e.value)
    assert set(e.value.candidates) == {"red_box", "blue_crate", "green_box"}


def test_missing_referent(model):
    with pytest.raises(NoReferentError) as e:
        model.ground("go to the purple cone", WORLD,
                     parses=tree("(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ purple) (NN cone)))))"))
    assert "the purple cone" in str(e.value)


def test_unseen_synonyms_through_lexicon_classes(model):
    # "walk", "pylon"-free: "walk" and "beside" never appear in training; their classes do
    g = model.ground("walk beside the green box", WORLD,
                     parses=tree("(S (VP (VB walk) (PP (IN beside) (NP (DT the) (JJ green) (NN box)))))"))
    assert set(g.explicit) == {prox("green_box")}
    g = model.ground("reach the chair", WORLD, parses=tree("(S (VP (VB reach) (NP (DT the) (NN seat))))"))
    assert set(g.explicit) == {prox("yellow_chair")}


def test_path_window_from_while_clause(model):
    text = ("(S (VP (VB go) (PP (TO to) (NP (DT the) (JJ green) (NN box))) (SBAR (IN while) (VP (VBG staying) "
            "(PP (RB away) (IN from) (NP (DT the) (NN chair)))))))")
    g = model.ground("go to the green box while staying away from the chair", WORLD, parses=tree(text))
    assert set(g.explicit) == {prox("green_box"), prox("yellow_chair", window="path", expr="inverted")}


def test_gripper_sets_the_parent(model):
    text = "(S (VP (VB put) (NP (PRP$ your) (NN hand)) (PP (IN near) (NP (DT the) (JJ red) (NN box)))))"
    g = model.ground("put your hand near the red box", WORLD, parses=tree(text))
    assert set(g.explicit) == {prox("red_box", parent="gripper")}


def test_beam_width_one_and_larger_agree_here_and_count_factors(model):
    text = ("(S (VP (VB move) (PP (IN near) (NP (NP (DT the) (JJ red) (NN box)) (CC and) "
            "(NP (DT the) (JJ blue) (NN crate))))))")
    narrow = DCG(beam_width=1).fit(training_set())
    wide = DCG(beam_width=6).fit(training_set())
    g1 = narrow.ground("x", WORLD, parses=tree(text))
    g6 = wide.ground("x", WORLD, parses=tree(text))
    assert g1.constraint_set == g6.constraint_set
    # beam 1: each phrase is evaluated once: objects x 2, regions x 2, variables x 3
    n = len(WORLD.names)
    # 16 signatures: SPEC section 4's 14 and SPEC 9.8's holding(gripper, X) at the end and along the path
    assert g1.factor_evaluations == ((n + 2) * 2, (n + 2) * 2, (n + 2) * 2, 6 * n * 2, 16 * n * 3)
    assert g6.total_factor_evaluations > g1.total_factor_evaluations
    assert g6.log_probability >= g1.log_probability - 1e-9


def test_save_load_round_trip_identical(model, tmp_path):
    folder = model.save(tmp_path / "m", held_out_score=0.9)
    doc = json.loads((folder / "model.json").read_text())
    assert doc["kind"] == "dcg" and doc["format_version"] == 1 and doc["held_out_score"] == 0.9
    assert set(doc["package_versions"]) >= {"drake_dcg", "numpy", "scipy", "nltk"}
    assert len(doc["training"]["sha256"]) == 64 and "types" in doc["lexicon"]
    loaded = load_model(folder)
    assert isinstance(loaded, DCG)
    for text in ["(S (VP (VB approach) (NP (DT the) (JJ red) (NN box))))",
                 "(S (VP (VB go) (PP (TO to) (DT the) (NN left) (IN of) (NP (DT the) (JJ green) (NN box)))))"]:
        a = model.ground("x", WORLD, parses=tree(text))
        b = loaded.ground("x", WORLD, parses=tree(text))
        assert a.constraints == b.constraints
        assert [p.symbols for p in a.phrases] == [p.symbols for p in b.phrases]


def test_damaged_model_rejected(model, tmp_path):
    folder = model.save(tmp_path / "m")
    (folder / "weights.npz").write_bytes(b"not an npz")
    with pytest.raises(ModelFormatError, match="damaged"):
        DCG.load(folder)
    folder = model.save(tmp_path / "m2")
    doc = json.loads((folder / "model.json").read_text())
    doc["format_version"] = 99
    (folder / "model.json").write_text(json.dumps(doc))
    with pytest.raises(ModelFormatError, match="format_version"):
        load_model(folder)
    (folder / "model.json").unlink()
    with pytest.raises(ModelFormatError, match="missing"):
        DCG.load(folder)


def test_json_output_keys(model):
    g = model.ground("approach the red box", WORLD, parses=tree("(S (VP (VB approach) (NP (DT the) (JJ red) (NN box))))"))
    d = g.to_json(WORLD)
    assert list(d) == ["schema_version", "instruction", "parse", "constraints", "parse_ms", "inference_ms",
                       "conflicts", "scene"]
    assert d["schema_version"] == 3 and d["parse"].startswith("(S (VP (VB approach)")
    assert all(set(c) == {"relation", "parent", "child", "window", "expression", "probability"}
               for c in d["constraints"])
    assert d["conflicts"] == [] and len(d["scene"]["objects"]) == 4
    json.dumps(d)


def test_example_json_round_trip(tmp_path):
    from drake_dcg.inference.examples import load_examples, save_examples
    exs = training_set()
    save_examples(tmp_path / "ex.jsonl", exs)
    back = load_examples(tmp_path / "ex.jsonl")
    assert [e.to_dict() for e in back] == [e.to_dict() for e in exs]



def _relational_scene():
    from drake_dcg.scene.schema import parse_scene

    return parse_scene({"objects": [
        {"name": "desk_1", "type": "table", "color": "white", "pose": [3.0, 2.0, 0.0]},
        {"name": "box_near", "type": "box", "color": "green", "pose": [3.0, 0.8, 0.0]},
        {"name": "box_far", "type": "box", "color": "green", "pose": [-3.0, -1.0, 0.0]},
        {"name": "stool", "type": "chair", "color": "black", "pose": [-3.0, 2.0, 0.0]},
    ]}, "relational test scene")


def test_kbest_parses_pick_the_attachment_that_grounds():
    """'go to the green box near the table' parses two ways; only the relational NP picks one box."""
    s = _relational_scene()
    train = training_set() + [
        example_from_tree(
            "rel", s,
            "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (JJ green) (NN box)) (PP (IN near) (NP (DT the) (NN stool)))))))",
            [[prox("box_far")], [("near", "box_far")], ["box_far"], ["box_near", "box_far"],
             [("near", "stool")], ["stool"]]),
        example_from_tree(
            "rel2", s,
            "(S (VP (VB approach) (NP (NP (DT the) (NN box)) (SBAR (WDT that) (VBZ is) (PP (IN near) (NP (DT the) (NN desk)))))))",
            [[prox("box_near")], ["box_near"], ["box_near", "box_far"], [("near", "desk_1")], ["desk_1"]]),
    ]
    m = DCG().fit(train)
    g = m.ground("go to the green box near the table", WorldModel.from_scene(s))
    assert set(g.explicit) == {prox("box_near")}
    assert g.parse_ms is not None and g.parse_ms >= 0 and g.parses_tried >= 2
    assert "(NP (NP (DT the) (JJ green) (NN box)) (PP (IN near)" in g.parse.bracketed()


def test_evaluate_reports_errors_as_wrong(model):
    from drake_dcg.cases import Case
    from drake_dcg.inference.evaluate import evaluate

    good = Case("ok", SCENE, "approach the red box", tuple(with_implicit_constraints([prox("red_box")], WORLD.names)))
    bad = Case("amb", SCENE, "go to the box", ())
    r = evaluate(model, [good, bad])
    assert (r["n"], r["correct"], r["accuracy"]) == (2, 1, 0.5)
    assert r["cases"][0]["correct"] and r["cases"][0]["error"] is None
    assert not r["cases"][1]["correct"] and r["cases"][1]["error"].startswith("question: Which box")
    # a case answered with a question carries it, so a report can show what was asked (issue 22)
    assert set(r["cases"][1]) == {"id", "correct", "predicted", "expected", "error", "question"}
    assert r["cases"][1]["question"]


def test_loaded_model_understands_words_added_to_the_lexicon_later(model, tmp_path):
    from drake_dcg.lexicon import load_lexicon

    folder = model.save(tmp_path / "m")
    extra = tmp_path / "more.yaml"
    extra.write_text("format_version: 1\nverbs:\n  go: [scoot]\ntypes:\n  box: {words: [tote]}\n")
    loaded = load_model(folder, lexicon=load_lexicon([extra]))
    g = loaded.ground("scoot to the red tote", WORLD)
    assert set(g.explicit) == {prox("red_box")}


def test_a_reading_that_drops_the_side_its_place_names_loses():
    """blind probe 5: a verb phrase of a shape no example showed kept the proximity and dropped
    the half-plane of "in front of X" (exit 0, another goal); such a reading now loses."""
    from types import SimpleNamespace as NS

    from drake_dcg.inference.dcg import DCG
    from drake_dcg.inference.errors import LostPlaceError
    from drake_dcg.symbols import Constraint, Region

    near = Constraint("proximity", "base", "counter", "terminal", "active")
    side = Constraint("half_plane_x", "base", "counter", "terminal", "active")
    space = NS(regions=[Region("front", "counter"), Region("near", "counter")],
               constraint=lambda var, v: (near, side)[var])
    vp = NS(kind="VP", index=0, children=(1, 2), text="stand in front of the counter 1 m from it", negated=False)
    pp_side = NS(kind="PP", index=1, children=(), text="in front of the counter")
    pp_dist = NS(kind="PP", index=2, children=(), text="1 m from it")
    infos = [vp, pp_side, pp_dist]
    with pytest.raises(LostPlaceError) as e:
        DCG._check_places(infos, {0: {(0, 1)}, 1: {0}, 2: {1}}, space)
    assert "in front of the counter" in str(e.value)
    DCG._check_places(infos, {0: {(0, 1), (1, 1)}, 1: {0}, 2: {1}}, space)  # the side kept: no complaint
    negated = NS(kind="VP", index=0, children=(1,), text="don't go in front of it", negated=True)
    DCG._check_places([negated, pp_side], {0: set(), 1: {0}}, space)
