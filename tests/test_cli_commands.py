"""The CLI subcommands in-process: SPEC section 6 keys, exit codes and messages."""
import io
import json
from pathlib import Path

import pytest

from drake_dcg.cli import main

DATA = Path(__file__).parent / "data" / "cases"
SPEC_GROUND_KEYS = ["schema_version", "instruction", "parse", "constraints", "parse_ms", "inference_ms",
                    "conflicts", "scene"]


def test_no_subcommand_explains_the_workflow(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "workflow" in out and "drake-dcg run" in out


def test_parse_prints_one_bracketed_tree_per_line(capsys):
    assert main(["parse", "go to the red box near the table"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) >= 2 and all(line.startswith("(S ") for line in lines)


@pytest.mark.parametrize("text, words", [
    ("", ["empty"]),
    ("go to the purple zeppelin", ["zeppelin", "word 5"]),
    ("go to the box, then the chair, then the table, then the box, then the chair, then the table, "
     "then the box", ["7 stages", "at most 6"]),
])
def test_parse_bad_input_exits_2_with_the_reason(capsys, text, words):
    assert main(["parse", text]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for w in words:
        assert w in err


def test_ground_json_has_the_spec_keys_and_the_example_set(capsys):
    assert main(["ground", "move near the red box and the blue crate", "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data) == SPEC_GROUND_KEYS
    got = {(c["relation"], c["parent"], c["child"], c["window"], c["expression"]) for c in data["constraints"]}
    expected = {("proximity", "base", "red_box", "terminal", "active"),
                ("proximity", "base", "blue_crate", "terminal", "active")}
    expected |= {("contact", "robot", o, "path", "inverted") for o in ("red_box", "blue_crate", "green_box",
                                                                       "yellow_chair")}
    assert got == expected
    assert all(0.0 <= c["probability"] <= 1.0 for c in data["constraints"])
    assert data["scene"]["objects"][0]["velocity"] == [0.0, 0.0]


def test_ground_prints_phrases_and_constraints_in_words(capsys):
    assert main(["ground", "touch the red box"]) == 0
    out = capsys.readouterr().out
    assert "NP   'the red box' -> red_box" in out
    assert "gripper touching red_box" in out


def test_ambiguous_reference_asks_which_naming_the_candidates(capsys):
    assert main(["ground", "go to the box"]) == 2  # SPEC 9.7: a question, exit 2 as before
    err = capsys.readouterr().err
    assert "Which box do you mean: 1 the" in err and "red box" in err and "green box" in err
    assert "Traceback" not in err


def test_eval_reports_accuracy_json(tmp_path, capsys):
    out = tmp_path / "report.json"
    assert main(["eval", str(DATA / "freeform.jsonl"), "--json", str(out), "-q"]) == 0
    report = json.loads(out.read_text())
    assert set(report) == {"accuracy", "n", "correct", "cases", "questions"}  # SPEC 6's keys, and 9.7's count
    assert report["n"] == 17
    assert report["questions"] == {"expected": 1, "asked_right": 1, "asked": 1}  # public-15 asks its two frames
    assert set(report["cases"][0]) == {"id", "correct", "predicted", "expected", "error"}


def test_shipped_model_grounds_every_dev_case():
    """The people-written development cases: the shipped model must get all of them."""
    from drake_dcg.cases import load_cases
    from drake_dcg.inference import load_model
    from drake_dcg.inference.evaluate import evaluate
    from drake_dcg.resources import default_model_dir

    report = evaluate(load_model(default_model_dir()), load_cases(DATA / "freeform.jsonl"))
    assert [c["id"] for c in report["cases"] if not c["correct"]] == []


def test_shipped_model_on_the_team_probe_set():
    from drake_dcg.cases import load_cases
    from drake_dcg.inference import load_model
    from drake_dcg.inference.evaluate import evaluate
    from drake_dcg.resources import default_model_dir

    report = evaluate(load_model(default_model_dir()), load_cases(DATA / "probe.jsonl"))
    assert report["accuracy"] >= 0.95, [c for c in report["cases"] if not c["correct"]]


def test_run_constraints_file_errors_are_named(tmp_path, capsys):
    bad = tmp_path / "c.json"
    bad.write_text('[{"relation": "proximity", "parent": "base", "child": "ghost_box"}]')
    assert main(["run", "--constraints", str(bad), "--no-sim"]) == 2
    assert "ghost_box" in capsys.readouterr().err
    bad.write_text('{"relation": ')
    assert main(["run", "--constraints", str(bad), "--no-sim"]) == 2
    assert "not valid JSON" in capsys.readouterr().err


@pytest.mark.slow
def test_run_given_constraints_without_simulation(tmp_path, capsys):
    cs = tmp_path / "c.json"
    cs.write_text(json.dumps([{"relation": "proximity", "parent": "base", "child": "red_box",
                               "window": "terminal", "expression": "active"}]))
    out = tmp_path / "run.json"
    assert main(["run", "--constraints", str(cs), "--no-sim", "--json", str(out), "-q"]) == 0
    data = json.loads(out.read_text())
    assert data["parse"] is None and data["inference_ms"] is None
    assert all(c["probability"] == 1.0 for c in data["constraints"])
    assert len(data["constraints"]) == 5  # the given one plus four implicit collision constraints
    assert data["plan"]["success"] and data["satisfied"] is True
    t = data["trajectory"]["t"]
    assert len(t) >= 2 and max(b - a for a, b in zip(t, t[1:])) <= 0.05 + 1e-9


@pytest.mark.slow
def test_run_infeasible_set_exits_3_naming_the_conflict(tmp_path, capsys):
    cs = tmp_path / "c.json"
    cs.write_text(json.dumps([{"relation": "proximity", "parent": "base", "child": "red_box"},
                              {"relation": "proximity", "parent": "base", "child": "red_box",
                               "expression": "inverted"}]))
    out = tmp_path / "run.json"
    assert main(["run", "--constraints", str(cs), "--json", str(out), "-q"]) == 3
    data = json.loads(out.read_text())
    assert data["plan"]["success"] is False and "red_box" in data["plan"]["message"]
    assert data["conflicts"]


@pytest.mark.slow
def test_shell_grounds_lines_from_standard_input(monkeypatch, capsys):
    monkeypatch.setattr("sys.stdin", io.StringIO("go to the green box\n:history\ngo to the box\n:quit\n"))
    assert main(["shell"]) == 0
    out = capsys.readouterr().out
    assert "base within 0.8 m of green_box" in out
    assert "1  go to the green box" in out
    assert "question: Which box do you mean: 1 the" in out  # SPEC 9.7: the shell asks


def test_a_low_probability_grounding_is_reported_with_its_alternatives(capsys, monkeypatch):
    """The robot does not guess silently: a variable the model is unsure of is shown with its values."""
    from drake_dcg.inference import dcg, load_model
    from drake_dcg.resources import default_model_dir, default_scene_path
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.world import WorldModel

    model = load_model(default_model_dir())
    world = WorldModel.from_scene(load_scene(default_scene_path()))
    assert model.ground("go to the green box", world).extra["uncertain"] == []
    monkeypatch.setattr(dcg, "UNSURE_BELOW", 1.01)  # every variable is "unsure" now
    g = model.ground("go to the green box", world)
    assert g.extra["uncertain"]
    assert set(g.extra["uncertain"][0]["values"]) == {"active", "inverted", "inactive"}
    assert main(["ground", "go to the green box"]) == 0
    assert "unsure: " in capsys.readouterr().err  # issue 11: doubt goes to stderr
    assert main(["ground", "go to the green box", "-q"]) == 0
    assert "unsure: " in capsys.readouterr().err  # ... also with -q


def test_bench_parse_prints_its_figures(capsys):
    assert main(["bench", "parse", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert "freeform" in out and "ratio" in out


@pytest.mark.slow
def test_run_html_replay_holds_the_goal_region(tmp_path):
    import base64
    import re

    html = tmp_path / "replay.html"
    assert main(["run", "go to the green box", "--html", str(html), "-q"]) == 0
    text = html.read_text()
    assert text.lstrip().lower().startswith("<!doctype html") or "<html" in text[:500].lower()
    blobs = [base64.b64decode(b) for b in re.findall(r"base64,([A-Za-z0-9+/=]+)", text)]
    assert any(b"goal_region" in b for b in blobs)


def test_conjoined_places_each_keep_their_goal_and_the_conflict_is_named(capsys):
    """SPEC 5: 'near X and far from X' holds both constraints, reported as a conflict."""
    assert main(["ground", "go near the red box and far from the red box", "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    explicit = {(c["relation"], c["expression"]) for c in data["constraints"] if c["parent"] == "base"}
    assert explicit == {("proximity", "active"), ("proximity", "inverted")}
    assert len(data["conflicts"]) == 1
    assert main(["ground", "go to the left of the red box and to the right of the red box", "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    sides = {(c["side"], c["frame"]) for c in data["constraints"] if c["relation"] == "side"}
    assert sides == {("left", "viewer"), ("right", "viewer")}  # SPEC 9.1: a box's sides as the robot sees it
    assert main(["ground", "go to the red box and to the green box", "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    near = {c["child"] for c in data["constraints"] if c["relation"] == "proximity"}
    assert near == {"red_box", "green_box"}


@pytest.mark.parametrize("probe", ["probe2.jsonl", "probe3.jsonl"])
def test_shipped_model_on_more_people_style_sets(probe):
    from drake_dcg.cases import load_cases
    from drake_dcg.inference import load_model
    from drake_dcg.inference.evaluate import evaluate
    from drake_dcg.resources import default_model_dir

    report = evaluate(load_model(default_model_dir()), load_cases(DATA / probe))
    assert report["accuracy"] >= 0.95, [c["id"] for c in report["cases"] if not c["correct"]]


@pytest.mark.parametrize("text, parent, window", [
    ("move your hand away from the green box", "gripper", "terminal"),
    ("keep your gripper away from the green box", "gripper", "path"),
    ("move yourself away from the green box", "base", "terminal"),
])
def test_a_named_robot_part_sets_the_parent_of_away(capsys, text, parent, window):
    assert main(["ground", text, "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    explicit = [c for c in data["constraints"] if c["parent"] != "robot"]
    assert [(c["relation"], c["parent"], c["child"], c["window"], c["expression"]) for c in explicit] == [
        ("proximity", parent, "green_box", window, "inverted")]


@pytest.mark.parametrize("text, relation", [("bring yourself to the green box", "proximity"),
                                            ("put the base near the green box", "proximity"),
                                            ("turn the robot to the green box", "orientation")])
def test_a_base_part_with_put_and_turn_verbs(capsys, text, relation):
    assert main(["ground", text, "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    explicit = [(c["relation"], c["parent"], c["child"]) for c in data["constraints"] if c["parent"] != "robot"]
    assert explicit == [(relation, "base", "green_box")]


def test_a_superlative_applies_after_the_relation_narrows_the_set(tmp_path, capsys):
    """SPEC 3: 'the biggest box near the table' is the biggest of the boxes near the table."""
    scene = tmp_path / "s.yaml"
    scene.write_text("objects:\n"
                     "  - {name: table_1, type: table, pose: [3.0, 0.0, 0.0]}\n"
                     "  - {name: small_box, type: box, size: [0.3, 0.3, 0.3], pose: [3.0, 1.0, 0.0]}\n"
                     "  - {name: mid_box, type: box, size: [0.5, 0.5, 0.5], pose: [3.0, -1.1, 0.0]}\n"
                     "  - {name: huge_box, type: box, size: [0.9, 0.9, 0.9], pose: [-3.0, 0.0, 0.0]}\n")
    assert main(["ground", "go to the biggest box near the table", "--scene", str(scene), "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    explicit = [(c["relation"], c["child"]) for c in data["constraints"] if c["parent"] != "robot"]
    assert explicit == [("proximity", "mid_box")]
    assert main(["ground", "go to the biggest box", "--scene", str(scene), "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [c["child"] for c in data["constraints"] if c["parent"] != "robot"] == ["huge_box"]
