"""Feature extraction: word classes, world geometry, candidate features."""
from __future__ import annotations

import numpy as np

from drake_dcg import features as F
from drake_dcg.inference.examples import phrase_from_bracketed
from drake_dcg.inference.space import SpaceConfig, SymbolSpace
from drake_dcg.lexicon import load_lexicon
from drake_dcg.scene.schema import load_scene
from drake_dcg.cases import load_cases
from drake_dcg.world import WorldModel

from pathlib import Path

DATA = Path(__file__).parent / "data" / "cases"
CLASSES = F.WordClasses(load_lexicon())


def _world(name):
    return WorldModel.from_scene(load_scene(DATA / "scenes" / name))


def test_word_classes_generalise_synonyms():
    assert CLASSES.verb("drive") == "go" and CLASSES.verb("visit") == "approach"
    assert CLASSES.verb("staying", ["away", "from"]) == "stay_away"
    assert CLASSES.verb("turn", ["to"]) == "face"
    assert CLASSES.verb("touching") == "touch"
    assert CLASSES.part("hand") == "gripper" and CLASSES.part("yourself") == "base"
    assert CLASSES.size("largest") == ("area", "max") and CLASSES.size("closest") == ("distance", "min")
    assert CLASSES.preposition(["to", "the", "left", "of"]) == "left"
    assert CLASSES.preposition(["away", "from"]) == "far"
    assert CLASSES.preposition(["behind"]) == "back"
    assert CLASSES.preposition(["beside"]) == "near"
    assert CLASSES.preposition(["with"]) == "with"
    assert CLASSES.noun_type("drum") == "barrel"


def test_world_regions_match_world_model():
    for scene in ("f_relational.yaml", "f_living.yaml", "f_kitchen.yaml"):
        w = _world(scene)
        wf = F.WorldFeatures.from_world(w, ("near", "far", "front", "back", "left", "right"))
        for r, rel in enumerate(wf.region_relations):
            for i, a in enumerate(w.names):
                for j, b in enumerate(w.names):
                    expected = a != b and w.relation_between(rel, a, b)
                    assert wf.regions[r, i, j] == expected, (rel, a, b)
        np.testing.assert_allclose(wf.distance, [w.distance_from_robot(n) for n in w.names])


def test_np_features_superlative_after_narrowing_and_relations():
    w = _world("f_sizes.yaml")  # big_box, small_box, mid_box (orange) and purple_ball
    space = SymbolSpace.from_world(w)
    wf = F.WorldFeatures.from_world(w, space.config.region_relations)
    infos = F.analyse(phrase_from_bracketed("(NP (DT the) (JJS biggest) (NN box))"), CLASSES)
    f = F.np_features(infos[-1], np.zeros(len(space.objects), bool), [], False, space, wf)
    col = F.NP_TEMPLATES.index("narrowed&ext")
    assert [space.objects[i].name for i in np.nonzero(f[:, col])[0]] == ["big_box"]
    assert f[space.object_index("purple_ball"), F.NP_TEMPLATES.index("type_disagree")]

    w = _world("f_relational.yaml")
    space = SymbolSpace.from_world(w)
    wf = F.WorldFeatures.from_world(w, space.config.region_relations)
    tree = phrase_from_bracketed("(NP (NP (DT the) (JJ red) (NN box)) (PP (IN near) (NP (DT the) (NN table))))")
    infos = F.analyse(tree, CLASSES)
    outer = infos[-1]
    inner = np.zeros(len(space.objects), bool)
    inner[[space.object_index("red_box_a"), space.object_index("red_box_b")]] = True
    f = F.np_features(outer, inner, [space.region_index("near", "table_1")], True, space, wf)
    col = F.NP_TEMPLATES.index("in_child&sat_region")
    assert [space.objects[i].name for i in np.nonzero(f[:, col])[0]] == ["red_box_a"]


def test_vp_features_match_children_and_signatures():
    w = _world("f_warehouse.yaml")
    space = SymbolSpace.from_world(w)
    names = F.vp_templates(space.config)
    objs = np.zeros(len(space.objects), bool)
    regions = np.zeros(len(space.regions), bool)
    regions[space.region_index("left", "red_box")] = True
    C = F.vp_features(objs, regions, np.zeros(len(space.variables), np.int64), space).toarray()
    v = space.variable_index(("half_plane_y", "base", "red_box", "terminal"))
    on = {names[i] for i in np.nonzero(C[v])[0]}
    assert on == {"half_plane_y|base|terminal", "half_plane_y|base|terminal&reg=left", "reg=left"}
    other = space.variable_index(("proximity", "base", "green_box", "terminal"))
    assert {names[i] for i in np.nonzero(C[other])[0]} == {"proximity|base|terminal",
                                                           "proximity|base|terminal&none", "none"}


def test_analyse_marks_referring_expressions_and_clauses():
    tree = phrase_from_bracketed(
        "(S (VP (VB go) (PP (TO to) (NP (NP (DT the) (NN box)) (PP (IN near) (NP (DT the) (NN table))))) "
        "(SBAR (IN while) (VP (VBG avoiding) (NP (DT the) (NN chair))))))")
    infos = F.analyse(tree, CLASSES)
    by_text = {(i.label, i.text): i for i in infos}
    assert by_text[("NP", "the box near the table")].referring
    assert not by_text[("NP", "the box")].referring
    assert by_text[("NP", "the table")].referring
    inner_vp = by_text[("VP", "avoiding the chair")]
    assert inner_vp.sbar == "while" and inner_vp.meaning == "stay_away"
    top = by_text[("VP", tree.text())]
    assert inner_vp.index in top.eff_children and "v=go" in top.lang


def test_paper_space_sizes():
    w = _world("f_warehouse.yaml")
    space = SymbolSpace.from_world(w, SpaceConfig.paper())
    assert (len(space.objects), len(space.regions), len(space.variables)) == (4, 4, 4)


def test_word_classes_read_only_the_lexicon(tmp_path):
    """The lexicon is the one source of word classes (no fallback table in features.py): a user
    file without the part, size or verb sections merges over the shipped ones, and a word it
    adds to a class is read in that class; a word no section lists has no class."""
    path = tmp_path / "mine.yaml"
    path.write_text("format_version: 1\nrobot_parts: {talon: {frame: gripper}}\n"
                    "size_adjectives: {wee: {property: area, direction: min}}\nverbs: {go: [mosey]}\n"
                    "prepositions: {alongside: {tags: [IN], relation: near}}\n", encoding="utf-8")
    mine = F.WordClasses(load_lexicon(extra=[path]))
    assert mine.part("talon") == "gripper" and mine.part("hand") == "gripper"
    assert mine.size("wee") == ("area", "min") and mine.size("largest") == ("area", "max")
    assert mine.verb("moseying") == "go" and mine.verb("visit") == "approach"
    assert mine.preposition(["alongside"]) == "near"
    for cls in (CLASSES, mine):
        assert cls.part("elbow") is None and cls.size("purple") is None and cls.verb("smash") is None
        assert cls.preposition(["amid"]) is None
    assert CLASSES.part("talon") is None and CLASSES.verb("mosey") is None
    # the split place heads of "to the left or the right of X" take the first head's relation
    assert CLASSES.preposition(["to", "the", "left", "or", "the", "right", "of"]) == "left"
    assert CLASSES.preposition(["in", "front", "of", "or", "behind"]) == "front"
    # a mapping without the sections has no such classes: no hidden copy of the shipped words
    from drake_dcg.lexicon import from_mapping
    bare = F.WordClasses(from_mapping({k: v for k, v in load_lexicon().raw.items()
                                       if k not in ("robot_parts", "size_adjectives")}, "<reduced>"))
    assert bare.part("hand") is None and bare.size("largest") is None and bare.verb("drive") == "go"
