"""Learning the DCG from constraint sets alone (SPEC 8.5): drake_dcg.inference.latent via corpus.training."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from drake_dcg.corpus.generator import generate
from drake_dcg.corpus.io import load_examples, read_jsonl
from drake_dcg.corpus.splits import split
from drake_dcg.corpus.training import TrainingError, strip_annotations, train
from drake_dcg.inference.dcg import DCG
from drake_dcg.inference.evaluate import evaluate
from drake_dcg.inference.latent import fit_unaligned
from drake_dcg.inference import load_model


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    # Round 1's forms and the staged ones: the cases below are made from its lines (every other
    # family the generator writes is trained from its sets in tests/test_sets_alone_families.py).
    from drake_dcg.corpus.staged import FORMS
    from drake_dcg.corpus.templates import ROUND1_TEMPLATES

    # 40 scenes: corpus B's round-2 templates take a share of them, and 40 keep ~240 round-1 lines
    path = generate("B", tmp_path_factory.mktemp("latent") / "b.jsonl", n=40, progress=False)
    return _write(path, [r for r in read_jsonl(path)
                         if r.get("template") in ROUND1_TEMPLATES | set(FORMS) and "alternatives" not in r])


@pytest.fixture(scope="module")
def sets_model(corpus, tmp_path_factory):
    out = tmp_path_factory.mktemp("latent_model") / "m"
    # A few lines no grounding of their parse explains from the set alone (a robot-relative
    # description inside a conjunction, e.g. "the black barrel and the basin on your right side";
    # experiment unaligned counts 8 of 2650) are left out, as `train --skip-unexplained` does.
    return train(corpus, out, sets_alone=True, progress=False, skip_unexplained=True), out


def _write(path: Path, records) -> Path:
    path.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    return path


def _case(record) -> dict:
    """A corpus line as a hand-written SPEC section 7 case: no annotations, no generator metadata."""
    return {k: v for k, v in strip_annotations(record).items() if k not in ("meta", "template")}


def _answers(model, corpus: Path) -> list:
    test = split(read_jsonl(corpus), "test")
    rep = evaluate(model, load_examples(corpus, test))
    rep = rep if isinstance(rep, dict) else rep.to_dict()
    return rep


def test_sets_alone_reaches_the_aligned_answers_on_held_out_scenes(corpus, sets_model):
    model, _ = sets_model
    aligned = train(corpus, None, progress=False)
    a, s = _answers(aligned, corpus), _answers(model, corpus)
    assert s["n"] >= 20
    # a tiny corpus (40 scenes): the 95 % target on all of corpus B is experiment unaligned's
    assert s["accuracy"] >= 0.9
    got = {c["id"]: c["correct"] for c in s["cases"]}
    want = {c["id"]: c["correct"] for c in a["cases"]}
    assert got == want


def test_staged_cases_are_learned_from_their_sets(corpus, sets_model):
    model, _ = sets_model
    staged = [r for r in split(read_jsonl(corpus), "train") if any(c.get("stage") for c in r["constraints"])]
    assert staged  # corpus B holds staged examples (SPEC 8.2)
    n_train = len(split(read_jsonl(corpus), "train"))
    unexplained = model.training_method_["unexplained"]
    assert unexplained <= 0.02 * n_train
    assert model.training_method_["unaligned"] == n_train - unexplained


def test_metadata_records_how_the_model_was_trained(sets_model):
    model, out = sets_model
    doc = json.loads((out / "model.json").read_text())
    t = doc["training"]
    assert t["method"] == "hard-em"
    assert t["unaligned"] == t["n_examples"] > 0 and t["aligned"] == 0
    assert 1 <= t["em_iterations"] <= 8 and t["objective"] > 0
    assert load_model(out).training_method_["em_iterations"] == t["em_iterations"]
    info = json.loads((out / "training.json").read_text())
    assert info["sets_alone"] is True and info["training"]["unaligned"] == t["unaligned"]


def test_mixed_file_keeps_annotations_and_learns_the_rest(corpus, tmp_path):
    recs = read_jsonl(corpus)
    mixed = [strip_annotations(r) if i % 2 else r for i, r in enumerate(recs)]
    path = _write(tmp_path / "mixed.jsonl", mixed)
    model = train(path, None, progress=False, skip_unexplained=True)  # see sets_model
    m = model.training_method_
    n_train = len(split(recs, "train"))
    assert m["aligned"] > 0 and m["unaligned"] > 0 and m["unexplained"] <= 0.02 * n_train
    assert m["aligned"] + m["unaligned"] + m["unexplained"] == n_train
    assert model.training_info_["held_out"]["accuracy"] >= 0.9  # a tiny corpus (40 scenes)


def test_unexplained_cases_are_all_named_and_skippable(corpus, tmp_path):
    recs = [_case(r) for r in read_jsonl(corpus)[:12]]
    no_implicit = dict(recs[1], constraints=[c for c in recs[1]["constraints"]
                                             if not (c["relation"] == "contact" and c["expression"] == "inverted")])
    unknown = dict(recs[2], instruction="go to the zebra")
    scene_names = [o["name"] for o in recs[3]["scene"]["objects"]]
    one_np = next(_case(r) for r in read_jsonl(corpus) if r.get("template") == "face")
    others = [n for n in [o["name"] for o in one_np["scene"]["objects"]]
              if n not in {c["child"] for c in one_np["constraints"] if c["expression"] == "active"}]
    extra = {"relation": "proximity", "parent": "base", "child": others[0], "window": "terminal",
             "expression": "active"}
    two_objects = dict(one_np, id="two-objects", constraints=one_np["constraints"] + [extra])
    lines = recs[:1] + [no_implicit, unknown, two_objects] + recs[4:]
    path = _write(tmp_path / "cases.jsonl", lines)
    with pytest.raises(TrainingError) as e:
        train(path, None, progress=False)
    msg = str(e.value)
    assert f"{path}:2" in msg and "implicit collision" in msg
    assert f"{path}:3" in msg and "zebra" in msg
    assert f"{path}:4" in msg and "two-objects" in msg
    assert "--skip-unexplained" in msg and scene_names  # every bad line, and the way out
    model = train(path, tmp_path / "m", progress=False, skip_unexplained=True)
    assert model.training_method_["unexplained"] == 3
    assert sorted(model.training_method_["unexplained_ids"]) == sorted([no_implicit["id"], unknown["id"],
                                                                        "two-objects"])
    assert model.training_info_["split"] == "all"  # hand-written cases: no scene split


def test_same_seed_same_weights(corpus, tmp_path):
    recs = [strip_annotations(r) for r in read_jsonl(corpus)[:60]]
    path = _write(tmp_path / "plain.jsonl", recs)
    a = train(path, tmp_path / "a", progress=False)
    b = train(path, tmp_path / "b", progress=False)
    for k in a.weights_:
        assert np.array_equal(a.weights_[k], b.weights_[k])
    assert (tmp_path / "a" / "weights.npz").read_bytes() == (tmp_path / "b" / "weights.npz").read_bytes()


def test_aligned_path_is_plain_dcg_fit(corpus):
    examples = load_examples(corpus, read_jsonl(corpus)[:80])
    ref = DCG().fit(examples)
    em = DCG()
    rep = fit_unaligned(em, examples, [])
    assert rep.n_unaligned == 0 and rep.iterations == 0
    for k in ref.weights_:
        assert np.allclose(ref.weights_[k], em.weights_[k])


def test_one_example_warns_what_the_model_never_saw(corpus, tmp_path):
    path = _write(tmp_path / "one.jsonl", [strip_annotations(read_jsonl(corpus)[0])])
    said: list[str] = []
    model = train(path, None, progress=False, log=said.append)
    warnings = model.training_method_["warnings"]
    assert warnings and all(any(w in s for s in said) for w in warnings)
    assert any("relation" in w for w in warnings) and any("verb meaning" in w for w in warnings)


def test_other_kinds_refuse_plain_lines(corpus, tmp_path):
    path = _write(tmp_path / "plain.jsonl", [strip_annotations(r) for r in read_jsonl(corpus)[:5]])
    with pytest.raises(TrainingError, match=r"plain.jsonl:1: .*--kind dcg"):
        train(path, None, kind="hybrid", progress=False)


def test_bench_train_reports_both_trainings_of_one_run(corpus):
    from drake_dcg.benchmarks.train import measure

    res = measure(corpus)
    for name in ("aligned", "sets_alone"):
        assert res[name]["n_train"] == len(read_jsonl(corpus)) and res[name]["fit_s"] > 0
    assert res["aligned"]["unexplained"] == 0
    assert res["sets_alone"]["unexplained"] <= 0.02 * res["sets_alone"]["n_train"]  # counted, not fatal
    assert res["sets_alone"]["em_iterations"] >= 1 and res["aligned"]["em_iterations"] == 0
    assert res["ratio_fit"] == pytest.approx(res["sets_alone"]["fit_s"] / res["aligned"]["fit_s"], rel=0.05)


@pytest.mark.slow
def test_experiment_unaligned_curve_and_table_ii(tmp_path, monkeypatch):
    from drake_dcg.experiments import run

    monkeypatch.setenv("DRAKE_DCG_CACHE", str(tmp_path / "cache"))
    md = run("unaligned", tmp_path, quick=True).read_text()
    data = json.loads((tmp_path / "unaligned.json").read_text())
    assert [r["label"] for r in data["curve"]] == ["50", "all"]
    for row in data["curve"]:
        assert set(row) >= {"aligned", "sets alone"} and 0 <= row["sets alone"]["held_out"] <= 1
    assert set(data["table_ii"]) == {"aligned", "sets alone"} and data["table_ii"]["sets alone"]["n_test"] > 0
    assert "Table II setting with sets alone" in md and (tmp_path / "unaligned.png").stat().st_size > 0
    assert isinstance(data["targets"]["dev_within_2_points"], bool)


def test_training_shows_progress_with_time_left(corpus, tmp_path, capsys):
    path = _write(tmp_path / "plain.jsonl", [_case(r) for r in read_jsonl(corpus)[:30]])
    said: list[str] = []
    train(path, None, progress=True, log=said.append)
    err = capsys.readouterr().err
    for stage in ("read plain.jsonl", "parse", "EM 1/8"):
        assert stage in err
    assert "<" in err  # tqdm's estimate of the time left: [elapsed<left, rate]
    assert any(s.startswith("EM iteration 1:") for s in said) and any(s.startswith("fitted in") for s in said)


def test_cli_train_on_plain_cases(corpus, tmp_path, capsys):
    from drake_dcg.cli import main

    recs = [_case(r) for r in read_jsonl(corpus)[:20]]
    good = _write(tmp_path / "good.jsonl", recs)
    assert main(["train", str(good), "--out", str(tmp_path / "m")]) == 0
    assert "learned from sets alone: 20 case(s), 0 annotated" in capsys.readouterr().out
    bad = _write(tmp_path / "bad.jsonl", recs[:3] + [dict(recs[3], instruction="go to the zebra")] + recs[4:])
    assert main(["train", str(bad), "--out", str(tmp_path / "n")]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:4: case '{recs[3]['id']}'" in err and "--skip-unexplained" in err
    assert not (tmp_path / "n").exists()
    assert main(["train", str(bad), "--out", str(tmp_path / "n"), "--skip-unexplained"]) == 0
    cap = capsys.readouterr()
    assert "1 unexplained case(s) left out" in cap.out and "EM iteration 1" in cap.err


def test_a_conflicting_set_is_explained_by_two_verb_phrases():
    """SPEC: "go near the desk and far from the desk" means both goals (a conflict); each conjunct
    gives one value of the same variable, so the set is learnable, not unexplained."""
    from drake_dcg.inference.examples import Example
    from drake_dcg.symbols import Constraint, with_implicit_constraints

    scene = {"robot": "mobile_manipulator", "robot_pose": [0, 0, 0],
             "objects": [{"name": "red_box", "type": "box", "color": "red", "pose": [2, 1, 0]},
                         {"name": "green_chair", "type": "chair", "color": "green", "pose": [-2, 1, 0]}]}
    near = Constraint("proximity", "base", "red_box", "terminal", "active")
    far = Constraint("proximity", "base", "red_box", "terminal", "inverted")
    sets = with_implicit_constraints([near, far], ["red_box", "green_chair"])
    ex = Example.from_dict({"id": "both", "scene": scene, "instruction": "go near the red box and far from the red box",
                            "constraints": [c.to_dict() for c in sets]})
    model = DCG()
    report = fit_unaligned(model, [], [(ex, "x:1")], iterations=2)
    assert report.unexplained == [] and report.n_unaligned == 1
    infos, gold, space = model.latent_groundings_["both"]
    vps = [g for i, g in zip(infos, gold) if i.kind == "VP"]
    assert {space.constraint(*vp[0]) for vp in vps if len(vp) == 1} == {near, far}


def test_a_case_with_alternatives_is_named_and_skippable(corpus, tmp_path):
    recs = [_case(r) for r in read_jsonl(corpus)[:8]]
    alt = {k: v for k, v in recs[2].items() if k != "constraints"}
    alt["alternatives"] = [recs[2]["constraints"], recs[2]["constraints"][1:]]
    path = _write(tmp_path / "alt.jsonl", recs[:2] + [alt] + recs[3:])
    with pytest.raises(TrainingError, match=rf"alt.jsonl:3: case '{alt['id']}': it gives alternatives"):
        train(path, None)
    model = train(path, None, skip_unexplained=True)
    assert model.training_method_["unexplained_ids"] == [alt["id"]] and model.training_method_["unaligned"] == 7
