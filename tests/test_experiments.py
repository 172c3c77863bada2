"""The paper's experiments: registry, the runtime space, and small end-to-end runs."""
from __future__ import annotations

import json

import pytest

from drake_dcg.experiments import REGISTRY, ExperimentError, run
from drake_dcg.experiments.runtime import power_set_candidates, scene_for, space_for
from drake_dcg.world import WorldModel


def test_registry_names_every_experiment():
    assert set(REGISTRY) == {"corpora", "accuracy", "runtime", "evaluations", "conjunction", "transfer", "dynamic",
                             "sequences", "endtoend", "unaligned", "unions", "pickplace", "coverage"}
    with pytest.raises(ExperimentError, match="unknown experiment 'speed'"):
        run("speed", "/nonexistent")


@pytest.mark.parametrize("n", range(1, 13))
def test_runtime_space_holds_n_constraints(n):
    world = WorldModel.from_scene(scene_for(n))
    space = space_for(world, n)
    assert len(space.variables) == n
    assert space.variables[0] == ("proximity", "base", "green_box", "terminal")
    if n >= 4:
        assert space.variables[3] == ("proximity", "base", "blue_box", "terminal")
    assert space.variable_index(space.variables[-1]) == n - 1


def test_g3_candidates_are_the_power_set():
    world = WorldModel.from_scene(scene_for(3))
    cands = power_set_candidates(3)(world)
    assert len(cands) == 8
    assert len({c.constraints for c in cands}) == 8


def test_conjunction_in_fifty_objects(tmp_path):
    md = run("conjunction", tmp_path, quick=True)
    data = json.loads((tmp_path / "conjunction.json").read_text())
    assert data["n_objects"] == 50 and data["correct"] is True
    assert data["inference_ms_median"] > 0
    assert "| inferred set correct | yes | yes |" in md.read_text()
    assert (tmp_path / "conjunction.png").stat().st_size > 1000


def test_evaluations_table_counts_per_phrase(tmp_path, monkeypatch):
    monkeypatch.setenv("DRAKE_DCG_CACHE", str(tmp_path / "cache"))
    md = run("evaluations", tmp_path, quick=True)
    data = json.loads((tmp_path / "evaluations.json").read_text())
    dcg = data["models"]["dcg"]["full"]
    labels = [p["label"] for p in dcg["phrases"]]
    assert labels.count("NP") == 3 and "PP" in labels and "VP" in labels
    assert dcg["total"] == sum(p["evaluations"] for p in dcg["phrases"]) > 0
    assert "base within 0.8 m of red_box at the end" in dcg["explicit"]
    assert "NP \"the red box\"" in md.read_text()


@pytest.mark.slow
def test_transfer_to_youbot(tmp_path, monkeypatch):
    monkeypatch.setenv("DRAKE_DCG_CACHE", str(tmp_path / "cache"))
    run("transfer", tmp_path, quick=True)
    data = json.loads((tmp_path / "transfer.json").read_text())
    assert data["youbot_examples_in_training"] == 0
    yb = data["robots"]["youbot"]
    assert yb["grounding_correct"] and yb["satisfied"]


@pytest.mark.slow
def test_dynamic_scenes_reach_the_moving_box(tmp_path):
    run("dynamic", tmp_path, quick=True)
    data = json.loads((tmp_path / "dynamic.json").read_text())
    assert len(data["scenes"]) == 3
    for label, d in data["scenes"].items():
        assert d["explicit"] == ["base within 0.8 m of blue_box at the end"], label
        assert d["satisfied"], (label, d["violations"])
    assert (tmp_path / "dynamic.png").exists()


@pytest.mark.slow
def test_accuracy_tables_put_the_paper_beside_ours(tmp_path):
    md = run("accuracy", tmp_path, quick=True).read_text()
    data = json.loads((tmp_path / "accuracy.json").read_text())
    assert data["table_ii"]["dcg"]["train"] == 1.0 and data["table_iii"]["dcg"]["dev"] == 1.0
    assert "88.54 %" in md and "76.74 %" in md  # the paper's Table II and III figures
    c = data["table_c"]["dcg"]  # corpus C (SPEC 9.8), trained on B + C, its held-out scenes
    assert c["n_test"] >= 30 and c["test"] >= 0.9 and "**Corpus C**" in md
    assert (tmp_path / "accuracy.png").stat().st_size > 1000


@pytest.mark.slow
def test_sequences_plan_each_stage_count(tmp_path):
    run("sequences", tmp_path, quick=True)
    data = json.loads((tmp_path / "sequences.json").read_text())
    assert sorted(data["stages"]) == ["1", "2"]
    for d in data["stages"].values():
        assert d["satisfied_rate"] == 1.0 and d["plan_s_per_stage_median"] > 0
        assert d["grounded_exactly"] == d["runs"] and not d["refused"]  # stages ground (inference.alternatives)
    assert (tmp_path / "sequences.png").exists() and "stages K" in (tmp_path / "sequences.md").read_text()
