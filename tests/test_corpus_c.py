"""Corpus C (SPEC 9.8's manipulation language): seeded, every phrase family and refusal, held-out
scenes, annotations that line up with the words, and the shipped grounding gets it right."""
import json

import pytest

from drake_dcg.cases import load_cases
from drake_dcg.corpus import generate, generate_examples, split
from drake_dcg.corpus.manipulation import FAMILIES, FAMILY_WEIGHTS, REFUSALS
from drake_dcg.inference.examples import tokenize
from drake_dcg.symbols import Constraint

N_SCENES = 40


@pytest.fixture(scope="module")
def corpus_c():
    return generate_examples("C", seed=0, n=N_SCENES, progress=False)


def test_generation_is_reproducible_and_seeded(corpus_c):
    again = generate_examples("C", seed=0, n=5, progress=False)
    assert again == [r for r in corpus_c if r["meta"]["scene_index"] < 5]
    other = generate_examples("C", seed=1, n=5, progress=False)
    assert [r["instruction"] for r in other] != [r["instruction"] for r in again]


def test_every_family_and_refusal_appears(corpus_c):
    seen = {r["template"] for r in corpus_c}
    assert set(FAMILIES) <= seen, set(FAMILIES) - seen
    assert set(REFUSALS) <= seen, set(REFUSALS) - seen
    assert set(FAMILY_WEIGHTS) == set(FAMILIES)


def test_scenes_are_schema_3_with_things_resting_on_surfaces(corpus_c):
    scene = corpus_c[0]["scene"]
    types = {o["type"] for r in corpus_c for o in r["scene"]["objects"]}
    assert {"block", "cup", "can", "shelf", "table"} <= types
    assert any(o.get("rests_on") for o in scene["objects"])
    assert {r["scene"]["robot"] for r in corpus_c} == {"mobile_manipulator", "youbot"}


def test_held_out_scenes_are_never_training_scenes(corpus_c):
    train, test = split(corpus_c, "train"), split(corpus_c, "test")
    assert train and test
    assert not {r["meta"]["scene_index"] for r in train} & {r["meta"]["scene_index"] for r in test}


def test_annotations_line_up_with_the_words(corpus_c):
    for r in corpus_c:
        if "exit" in r:
            assert r["exit"] == 2 and r["refuse"] and r["mentions"]
            continue
        tokens = tokenize(r["instruction"])
        leaves = [t.split(")")[0] for t in r["tree"].split(" ") if ")" in t]
        assert leaves == tokens, r["id"]
        names = {o["name"] for o in r["scene"]["objects"]}
        for p in r["phrases"]:
            start, end = p["span"]
            assert 0 <= start < end <= len(tokens)
            if p["label"] == "NP":
                assert set(p["objects"]) <= names, r["id"]


def test_sets_follow_spec_9_8(corpus_c):
    by_family = {}
    for r in corpus_c:
        by_family.setdefault(r["template"], []).append(r)
    for r in by_family["put_on"]:  # a put of an object not held: a pick-up stage first
        explicit = [Constraint.from_dict(c) for c in r["constraints"] if c["relation"] != "contact"]
        assert [(c.relation, c.stage) for c in explicit] == [("holding", 1), ("on", 2)]
        x = explicit[0].child
        assert explicit[1].parent == x
        contacts = {c["child"] for c in r["constraints"] if c["relation"] == "contact"}
        assert x not in contacts  # SPEC 9.8: an object moved gets no contact(robot, X)
    for r in by_family["pick_then_go"]:  # the held object stays held on the way
        rels = [(c["relation"], c["window"], c.get("stage")) for c in r["constraints"] if c["relation"] != "contact"]
        assert ("holding", "path", 2) in rels
    for r in by_family["go_and_pick"]:  # "go to Y and grab X": one stage holding both
        assert all("stage" not in c for c in r["constraints"])
    for r in by_family["two_moves"]:  # "put the Z next to it": "it" is the object the previous stage moved
        cs = [c for c in r["constraints"] if c["relation"] != "contact"]
        assert cs[-1]["child"] == cs[0]["child"] or cs[-2]["child"] == cs[0]["child"]


def test_refusal_cases_load_as_spec_9_7_cases(corpus_c, tmp_path):
    path = tmp_path / "c.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in corpus_c[:60]))
    cases = load_cases(path)
    assert any(c.refusal for c in cases) and any(not c.refusal for c in cases)


def test_shipped_model_grounds_held_out_scenes_exactly(corpus_c, tmp_path):
    from drake_dcg.inference import load_model
    from drake_dcg.inference.evaluate import evaluate
    from drake_dcg.resources import models_dir

    test = [r for r in split(corpus_c, "test") if r["meta"]["scene_index"] < 20]
    path = tmp_path / "test.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in test))
    report = evaluate(load_model(models_dir() / "default"), load_cases(path))
    wrong = [(c["id"], c["error"]) for c in report["cases"] if not c["correct"]]
    assert report["n"] >= 20 and not wrong, wrong


def test_cli_generates_corpus_c(tmp_path):
    from drake_dcg.cli import main

    out = tmp_path / "c.jsonl"
    assert main(["corpus", "generate", "C", "--out", str(out), "--scenes", "2", "-q"]) == 0
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert lines and all(x["meta"]["corpus"] == "C" for x in lines)


def test_plan_is_refused_for_corpus_c():
    from drake_dcg.corpus import GenerationError

    with pytest.raises(GenerationError, match="A and B only"):
        generate_examples("C", n=1, plan=True, progress=False)


def test_a_floor_in_a_case_is_a_landmark(corpus_c, tmp_path):
    rows = corpus_c
    floor = [r for r in rows if any(c.get("child") == "floor" for c in r.get("constraints", []))]
    assert floor, "some put-down goes to the floor"
    path = tmp_path / "f.jsonl"
    path.write_text(json.dumps(floor[0]) + "\n")
    assert load_cases(path)[0].constraints


def test_generate_writes_file(tmp_path):
    path = generate("C", tmp_path / "c.jsonl", n=1, progress=False)
    assert path.exists()
