"""Corpus generator, annotations, atomic io, loader errors, splits."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from drake_dcg.corpus import io as cio
from drake_dcg.corpus.generator import CORPORA, GenerationError, generate, generate_examples, corpus_stats
from drake_dcg.corpus.splits import split
from drake_dcg.corpus.templates import CORPUS_A_TEMPLATES, TEMPLATES, Goal, goal_constraints
from drake_dcg.language.tokenize import tokenize
from drake_dcg.symbols import Constraint, with_implicit_constraints


def C(rel, parent, child, window="terminal", expr="active"):
    return Constraint(rel, parent, child, window, expr)


@pytest.fixture(scope="module")
def corpus_b():
    return generate_examples("B", n=12, progress=False)


def _round1(corpus):
    """Round 1's templates (schema 2's stage and alternative forms are tested in test_stages_alternatives)."""
    return [e for e in corpus if e["template"] in TEMPLATES]


# -- SPEC section 5 table ---------------------------------------------------------
@pytest.mark.parametrize("goal, expected", [
    (Goal("go_near", ("x",)), [C("proximity", "base", "x")]),
    (Goal("approach", ("x",)), [C("proximity", "base", "x")]),
    (Goal("go_side", ("x",), "left"), [C("proximity", "base", "x"), C("half_plane_y", "base", "x")]),
    (Goal("go_side", ("x",), "right"),
     [C("proximity", "base", "x"), C("half_plane_y", "base", "x", expr="inverted")]),
    (Goal("go_side", ("x",), "front"), [C("proximity", "base", "x"), C("half_plane_x", "base", "x")]),
    (Goal("approach_side", ("x",), "back"),
     [C("proximity", "base", "x"), C("half_plane_x", "base", "x", expr="inverted")]),
    (Goal("leave", ("x",)), [C("proximity", "base", "x", expr="inverted")]),
    (Goal("go_away", ("x",)), [C("proximity", "base", "x", expr="inverted")]),
    (Goal("face", ("x",)), [C("orientation", "base", "x")]),
    (Goal("touch", ("x",)), [C("contact", "gripper", "x")]),
    (Goal("gripper_near", ("x",)), [C("proximity", "gripper", "x")]),
    (Goal("gripper_away", ("x",)), [C("proximity", "gripper", "x", expr="inverted")]),
    (Goal("gripper_stay_away", ("x",)), [C("proximity", "gripper", "x", "path", "inverted")]),
    (Goal("while_away", ("x",)), [C("proximity", "base", "x", "path", "inverted")]),
    (Goal("stay_away", ("x",)), [C("proximity", "base", "x", "path", "inverted")]),
    (Goal("without_touching", ("x",)), [C("contact", "robot", "x", "path", "inverted")]),
    (Goal("go_near", ("x", "y")), [C("proximity", "base", "x"), C("proximity", "base", "y")]),
])
def test_goal_constraints_follow_spec_table(goal, expected):
    assert goal_constraints(goal) == expected


def test_corpus_a_has_eight_templates():
    assert len(CORPUS_A_TEMPLATES) == 8 and all(t in TEMPLATES for t in CORPUS_A_TEMPLATES)


# -- determinism --------------------------------------------------------------------
def test_generation_is_reproducible_by_seed(corpus_b):
    again = generate_examples("B", n=12, progress=False)
    assert again == corpus_b
    other = generate_examples("B", n=12, seed=1, progress=False)
    assert [e["instruction"] for e in other] != [e["instruction"] for e in corpus_b]


def test_items_do_not_depend_on_corpus_size(corpus_b):
    small = generate_examples("B", n=5, progress=False)
    assert small == [e for e in corpus_b if e["meta"]["scene_index"] < 5]


def test_parallel_generation_matches_serial(corpus_b):
    par = generate_examples("B", n=12, workers=2, progress=False)
    assert par == corpus_b


def test_unknown_corpus_is_rejected():
    with pytest.raises(GenerationError, match=r"unknown corpus 'D' \(known: A, B, C\)"):
        generate_examples("D", n=1, progress=False)


# -- annotations ----------------------------------------------------------------------
def test_annotations_consistent_with_constraints(corpus_b):
    assert len(corpus_b) >= 40
    for ex in _round1(corpus_b):
        tokens = tokenize(ex["instruction"])
        assert tokens == ex["instruction"].split()
        names = [o["name"] for o in ex["scene"]["objects"]]
        anns = ex["phrases"]
        top = anns[0]
        assert top["label"] == "VP" and top["span"] == [0, len(tokens)]
        explicit = [Constraint.from_dict(c) for c in top["constraints"]]
        full = with_implicit_constraints(explicit, names)
        assert set(full) == {Constraint.from_dict(c) for c in ex["constraints"]}, ex["instruction"]
        for a in anns:
            s, e = a["span"]
            assert 0 <= s < e <= len(tokens)
            if a["label"] == "NP":
                assert a["objects"], ex["instruction"]
                assert all(o in names or o in ({"part": "base"}, {"part": "gripper"}) for o in a["objects"])
            if a["label"] == "PP":
                assert all(r["child"] in names for r in a["regions"])


def test_template_constraints_appear_in_verb_phrases(corpus_b):
    for ex in _round1(corpus_b):
        t = TEMPLATES[ex["template"]]
        explicit = {Constraint.from_dict(c) for c in ex["phrases"][0]["constraints"]}
        relations = {(g[0]) for g in t.goals}
        if "touch" in relations:
            assert any(c.relation == "contact" and c.parent == "gripper" for c in explicit)
        if "face" in relations:
            assert any(c.relation == "orientation" for c in explicit)
        if "gripper_near" in relations:
            assert any(c.relation == "proximity" and c.parent == "gripper" for c in explicit)
        if t.modifier == "while_away":
            assert any(c.window == "path" and c.relation == "proximity" for c in explicit)


def test_goal_noun_phrases_pick_one_object(corpus_b):
    """Each NP directly under a VP/PP names exactly one object (referring expressions are unambiguous)."""
    for ex in _round1(corpus_b):
        anns = ex["phrases"]
        nps = [a for a in anns if a["label"] == "NP"]
        for a in nps:
            inner = [b for b in nps if b is not a and a["span"][0] <= b["span"][0] and b["span"][1] <= a["span"][1]]
            outer = [b for b in nps if b is not a and b["span"][0] <= a["span"][0] and a["span"][1] <= b["span"][1]]
            conj = len(a["objects"]) > 1 and len(inner) >= 2
            plural = any(t.endswith("s") and not t.endswith("ss") for t in [ex["instruction"].split()[a["span"][1] - 1]]) \
                and len(a["objects"]) > 1  # SPEC 8.4 plurals: "the cones" is every cone
            if not outer and not conj and not plural:
                assert len(a["objects"]) == 1, (ex["instruction"], a)


def test_trees_are_among_the_parsers_parses(corpus_b):
    from drake_dcg.language.parser import parse

    for ex in corpus_b[:30]:
        trees = [p.bracketed() for p in parse(ex["instruction"], k=5)]
        assert ex["tree"] in trees, ex["instruction"]


# Templates a sampled scene seldom fits (going near every object of a type needs them close
# together): a small corpus may hold none, so they are checked on a scene they fit instead.
_RARE_FIT = {"near_plural"}


def test_corpus_b_covers_every_template_and_both_robots():
    ex = generate_examples("B", n=130, progress=False)  # enough items for every other template to appear
    stats = corpus_stats(ex)
    from drake_dcg.corpus.staged import FORMS

    assert set(TEMPLATES) - _RARE_FIT <= set(stats["templates"]) <= set(TEMPLATES) | set(FORMS)
    assert set(stats["robots"]) == {"mobile_manipulator", "youbot"}
    for key in ("np_conjunction", "vp_conjunction", "relational_np", "size_word", "path_window", "gripper"):
        assert stats["phenomena"][key] > 0, key


def test_rarely_fitting_templates_are_realised_where_they_fit():
    from drake_dcg.corpus.generator import make_item
    from drake_dcg.corpus.phrases import Words
    from drake_dcg.lexicon import load_lexicon
    from drake_dcg.scene.schema import parse_scene

    cone = {"type": "cone", "size": [0.3, 0.3, 0.5]}
    scene = parse_scene({"robot": "mobile_manipulator", "robot_pose": [0, 0, 0], "workspace": [-5, 5, -5, 5],
                         "objects": [{"name": "red_cone", "color": "red", "pose": [2.0, 0.3, 0.0], **cone},
                                     {"name": "blue_cone", "color": "blue", "pose": [2.0, -0.3, 0.0], **cone},
                                     {"name": "green_box", "type": "box", "color": "green", "pose": [-2, 2, 0]}]})
    for name in sorted(_RARE_FIT):
        exs = make_item(scene, TEMPLATES[name], 7, 2, words=Words.from_lexicon(load_lexicon()), variation=0.5)
        assert exs and all(e["template"] == name for e in exs), name


def test_corpus_a_shape_and_split():
    ex = generate_examples("A", progress=False)
    assert len(ex) == 384
    assert len(split(ex, "train")) == 96 and len(split(ex, "test")) == 288
    counts = corpus_stats(ex)["templates"]
    assert counts == {t: 48 for t in CORPUS_A_TEMPLATES}


# -- io ---------------------------------------------------------------------------------
def test_corpus_lines_load_as_training_examples(corpus_b, tmp_path):
    from drake_dcg.inference.examples import Example

    path = cio.write_jsonl(tmp_path / "b.jsonl", corpus_b)
    exs = cio.load_examples(path)
    assert len(exs) == len(corpus_b) and all(isinstance(e, Example) for e in exs)
    assert exs[0].phrases and exs[0].tree == corpus_b[0]["tree"]


def test_generate_writes_a_loadable_corpus(tmp_path):
    out = generate("B", tmp_path / "b.jsonl", n=3, progress=False)
    recs = cio.read_jsonl(out)
    assert recs == generate_examples("B", n=3, progress=False)
    assert not list(tmp_path.glob(".*.tmp"))
    # readable by the SPEC section 7 case loader too
    from drake_dcg.cases import load_cases

    assert len(load_cases(out)) == len(recs)


def test_interrupted_write_leaves_previous_file(tmp_path, monkeypatch):
    target = tmp_path / "c.jsonl"
    cio.write_jsonl(target, [{"a": 1}])

    def records():
        yield {"a": 2}
        raise KeyboardInterrupt  # the user pressed Ctrl-C half-way

    with pytest.raises(KeyboardInterrupt):
        cio.write_jsonl(target, records())
    assert target.read_text() == '{"a":1}\n'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.jsonl"]


def _good_line():
    return generate_examples("B", n=1, progress=False)[0]


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d.pop("instruction"), "field 'instruction' is missing"),
    (lambda d: d["constraints"][0].update(relation="hover"), "field 'constraints[0]'"),
    (lambda d: d["phrases"][1].update(span=[3, 99]), "field 'phrases[1].span'"),
    (lambda d: d["phrases"][0].update(label="XP"), "field 'phrases[0].label'"),
    (lambda d: d["constraints"][0].update(child="ghost"), "field 'constraints[0].child'"),
])
def test_loader_errors_name_line_and_field(tmp_path, mutate, field):
    good = _good_line()
    bad = json.loads(json.dumps(good))
    mutate(bad)
    path = tmp_path / "bad.jsonl"
    path.write_text(json.dumps(good) + "\n" + json.dumps(bad) + "\n")
    with pytest.raises(cio.CorpusFormatError) as e:
        cio.read_jsonl(path)
    assert f"{path}:2" in str(e.value) and field in str(e.value)


def test_loader_reports_bad_json_with_line(tmp_path):
    path = tmp_path / "x.jsonl"
    path.write_text('{"id": 1}\n{not json\n')
    with pytest.raises(cio.CorpusFormatError, match=r"x.jsonl:1: field 'scene' is missing"):
        cio.read_jsonl(path)
    path.write_text(json.dumps(_good_line()) + "\n{not json\n")
    with pytest.raises(cio.CorpusFormatError, match=r"x.jsonl:2: not valid JSON"):
        cio.read_jsonl(path)


# -- training round trip ------------------------------------------------------------------
def test_train_save_load_eval_round_trip(tmp_path):
    from drake_dcg.corpus.training import TRAINING_FILE, evaluate_records, train
    from drake_dcg.inference import load_model

    path = generate("B", tmp_path / "tiny.jsonl", n=40, progress=False)
    model = train(path, tmp_path / "model", kind="dcg")
    info = json.loads((tmp_path / "model" / TRAINING_FILE).read_text())
    assert info["corpus_name"] == "B" and info["n_train"] > 0 and 0.0 <= info["held_out"]["accuracy"] <= 1.0
    loaded = load_model(tmp_path / "model")
    test = split(cio.read_jsonl(path), "test")
    a = evaluate_records(model, test, path)
    b = evaluate_records(loaded, test, path)
    assert a["n"] == len(test) and a["correct"] == b["correct"]
    assert [c["predicted"] for c in a["cases"]] == [c["predicted"] for c in b["cases"]]
    assert a["accuracy"] >= 0.6
