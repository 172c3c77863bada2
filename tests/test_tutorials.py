"""The numbered tutorials run as scripts (`--test`, shortened) and show what they claim.

Each is run with runpy as __main__ with sys.argv patched, the way a user runs
it; the files it writes must exist and be non-empty, and the facts it prints
(satisfied, grounded targets, accuracies) must be there.
"""
from __future__ import annotations

import json
import os
import re
import runpy
import sys
from pathlib import Path

import pytest

TUTORIALS = Path(__file__).resolve().parent.parent / "tutorials"


def run_tutorial(name: str, out: Path, capsys, monkeypatch) -> str:
    monkeypatch.setattr(sys, "argv", ["x", "--test", "--out", str(out)])
    runpy.run_path(str(TUTORIALS / name), run_name="__main__")
    return capsys.readouterr().out


def nonempty(path: Path) -> bool:
    return path.is_file() and path.stat().st_size > 0


def test_every_tutorial_is_listed_and_documented():
    scripts = sorted(p.name for p in TUTORIALS.glob("[0-9][0-9]_*.py"))
    assert scripts == ["01_parse_and_ground.py", "02_plan_and_simulate.py", "03_compose_in_a_diagram.py",
                       "04_corpus_train_eval.py", "05_extend_vocabulary.py", "06_transfer_to_youbot.py",
                       "07_stages_and_alternatives.py", "08_learn_from_sets.py", "09_pick_and_place.py",
                       "10_teach_a_manipulation_verb.py", "11_answer_a_question.py"]
    readme = (TUTORIALS / "README.md").read_text(encoding="utf-8")
    for name in scripts:
        assert name in readme
        text = (TUTORIALS / name).read_text(encoding="utf-8")
        doc = text.split('"""')[1]
        assert "What you will learn" in doc and "--test" in doc and "--out" in text


def test_01_parse_and_ground(tmp_path, capsys, monkeypatch):
    out = run_tutorial("01_parse_and_ground.py", tmp_path, capsys, monkeypatch)
    # k-best: the ambiguous sentence has both attachments, the NP one first.
    assert "parse 1 (log-probability" in out and "parse 2 (log-probability" in out
    assert re.search(r"tried [2-9] parse\(s\)", out)  # the grounder grounds every parse it is given
    assert "NP  'the box near the table' -> object red_box" in out
    assert "base within 0.8 m of red_box at the end" in out
    assert "base within 0.8 m of blue_crate at the end" in out
    assert "robot never touching yellow_chair all along the path" in out
    assert "UnknownWordError" in out and "elephant" in out
    doc = json.loads((tmp_path / "ground.json").read_text())
    assert doc["schema_version"] == 3 and doc["instruction"] == "move near the red box and the blue crate"
    explicit = {(c["relation"], c["parent"], c["child"]) for c in doc["constraints"] if c["parent"] != "robot"}
    assert explicit == {("proximity", "base", "red_box"), ("proximity", "base", "blue_crate")}
    assert nonempty(tmp_path / "scene_ambiguous.yaml")


@pytest.mark.slow
def test_02_plan_and_simulate(tmp_path, capsys, monkeypatch):
    out = run_tutorial("02_plan_and_simulate.py", tmp_path, capsys, monkeypatch)
    assert "satisfied: True" in out and "BROKEN" not in out
    html, png = tmp_path / "replay.html", tmp_path / "plot.png"
    assert nonempty(html) and nonempty(png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "<html" in html.read_text(encoding="utf-8")[:2000].lower()
    run = json.loads((tmp_path / "run.json").read_text())
    assert run["satisfied"] is True and run["plan"]["success"] is True
    t = run["trajectory"]["t"]
    assert len(t) >= 20 * (t[-1] - t[0])  # at least 20 Hz


@pytest.mark.slow
def test_03_compose_in_a_diagram(tmp_path, capsys, monkeypatch):
    out = run_tutorial("03_compose_in_a_diagram.py", tmp_path, capsys, monkeypatch)
    assert "base within 0.8 m of blue_crate at the end" in out
    assert "robot ends near the moving target: True" in out
    assert "grounder error: none" in out and "planner status: tracking" in out  # still following the crate
    assert out.count(" ok     solved") >= 2  # it replanned while the crate moved
    assert nonempty(tmp_path / "replay.html") and nonempty(tmp_path / "plot.png")


@pytest.mark.slow
def test_07_stages_and_alternatives(tmp_path, capsys, monkeypatch):
    out = run_tutorial("07_stages_and_alternatives.py", tmp_path, capsys, monkeypatch)
    assert "grounded by the shipped model" in out
    assert "2 alternatives of 3 stages" in out and "<- executed" in out
    assert "planner status: done" in out and "every stage satisfied: True" in out
    for k in (1, 2, 3):
        assert f"stage {k} from t=" in out
    doc = json.loads((tmp_path / "run.json").read_text())
    assert len(doc["trajectory"]["stage_ends"]) == 3 and doc["chosen"] in (0, 1)
    assert nonempty(tmp_path / "plot.png") and nonempty(tmp_path / "replay.html")


def test_04_corpus_train_eval(tmp_path, capsys, monkeypatch):
    out = run_tutorial("04_corpus_train_eval.py", tmp_path, capsys, monkeypatch)
    assert "held-out accuracy" in out and "cases accuracy" in out
    for name in ("corpus.jsonl", "cases.jsonl", "default.yaml", "model/model.json", "model/weights.npz"):
        assert nonempty(tmp_path / name), name
    report = json.loads((tmp_path / "eval.json").read_text())
    assert report["n"] == 6 and report["accuracy"] >= 0.5
    # The cases file it wrote is a valid SPEC section 7 file the CLI evaluates the same way.
    from drake_dcg.cli import main as cli_main
    assert cli_main(["eval", str(tmp_path / "cases.jsonl"), "--model", str(tmp_path / "model"), "-q",
                     "--json", str(tmp_path / "cli_eval.json")]) == 0
    assert json.loads((tmp_path / "cli_eval.json").read_text())["correct"] == report["correct"]


@pytest.mark.slow
def test_05_extend_vocabulary(tmp_path, capsys, monkeypatch):
    before = os.environ.get("DRAKE_DCG_LEXICON")
    out = run_tutorial("05_extend_vocabulary.py", tmp_path, capsys, monkeypatch)
    assert os.environ.get("DRAKE_DCG_LEXICON") == before  # the tutorial restores the environment
    assert "(VB scoot) (PP (TO to) (NP (DT the) (NN pail)))" in out
    assert "unknown type 'bucket'" in out  # the shipped lexicon rejects the new type by name
    assert "new words grounded: True" in out
    assert "swapped in: base within 0.8 m of red_bucket at the end" in out
    assert "satisfied: True" in out
    for name in ("my_words.yaml", "bucket_scene.yaml", "corpus.jsonl", "model/model.json", "plot.png"):
        assert nonempty(tmp_path / name), name
    # The saved model carries the extended lexicon: it parses the new verb with no environment setting.
    from drake_dcg.inference import load_model
    assert load_model(tmp_path / "model").lexicon_.verb_meaning("scoot") == "go"


@pytest.mark.slow
def test_06_transfer_to_youbot(tmp_path, capsys, monkeypatch):
    out = run_tutorial("06_transfer_to_youbot.py", tmp_path, capsys, monkeypatch)
    assert "0 youbot examples in training" in out
    assert "robot youbot" in out
    assert "grounded: base on green_box's own left side at the end" in out
    assert "satisfied: True" in out
    assert nonempty(tmp_path / "plot_1.png") and nonempty(tmp_path / "model" / "training.json")
    info = json.loads((tmp_path / "model" / "training.json").read_text())
    assert info["exclude_robot"] == "youbot"


def test_08_learn_from_sets(tmp_path, capsys, monkeypatch):
    before = os.environ.get("DRAKE_DCG_LEXICON")
    out = run_tutorial("08_learn_from_sets.py", tmp_path, capsys, monkeypatch)
    assert os.environ.get("DRAKE_DCG_LEXICON") == before
    assert "The shipped model on 'dock at the blue pail': UnknownWordError" in out
    assert "Trained on 12 plain cases" in out and "warning: no example of the relation(s)" in out
    # groundings nobody annotated, learned per phrase from the sets
    assert "NP  'the red pail' -> red_bucket" in out
    assert ("VP  'dock at the red pail' -> proximity(base, red_bucket, terminal, active), "
            "orientation(base, red_bucket, terminal, active)") in out
    # the new words in a room the cases never showed
    assert ("'dock at the blue pail' -> base within 0.8 m of blue_bucket at the end (p=") in out
    assert "base facing blue_bucket" in out
    assert "'dock at the bucket' -> AmbiguousReferenceError" in out
    assert "new-room cases (never trained on): 6/6 correct" in out
    assert "every constraint satisfied: yes" in out
    info = json.loads((tmp_path / "model" / "training.json").read_text())
    assert info["training"]["method"] == "hard-em" and info["training"]["unaligned"] == 12


def test_10_teach_a_manipulation_verb(tmp_path, capsys, monkeypatch):
    before = os.environ.get("DRAKE_DCG_LEXICON")
    out = run_tutorial("10_teach_a_manipulation_verb.py", tmp_path, capsys, monkeypatch)
    assert os.environ.get("DRAKE_DCG_LEXICON") == before
    assert "The shipped model on 'snag the yellow cup': UnknownWordError" in out
    # learned from the sets: nobody annotated "snag"
    assert "VP  'snag the red cup' -> holding(gripper, red_cup, terminal, active)" in out
    assert "'snag the yellow cup' -> gripper holding yellow_cup at the end" in out
    # the taught pick-up inside SPEC 9.8's stages: "it" is the held cup; the can stays held on the way
    assert ("'snag the yellow cup and put it on the white shelf' -> gripper holding yellow_cup at the end of "
            "stage 1; yellow_cup resting on white_shelf at the end of stage 2") in out
    assert "gripper holding purple_can all along the path of stage 2" in out
    assert "'touch the green brick' -> gripper touching green_block" in out  # "touch" keeps its meaning
    assert "'snag the red table' -> refused" in out  # no holding candidate for a table
    assert "new-room cases (never trained on): 8/8 correct" in out
    info = json.loads((tmp_path / "model" / "training.json").read_text())
    assert info["training"]["method"] == "hard-em" and info["training"]["unaligned"] == 12


@pytest.mark.slow
def test_09_pick_and_place(tmp_path, capsys, monkeypatch):
    out = run_tutorial("09_pick_and_place.py", tmp_path, capsys, monkeypatch)
    assert "gripper holding blue_block at the end of stage 1" in out
    assert "planner status: done" in out and "on the shelf: True" in out
    for phase in ("reaching", "grasping", "carrying", "placing"):
        assert phase in out
    assert nonempty(tmp_path / "result.png")
