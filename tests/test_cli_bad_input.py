"""Bad input on the command line (SPEC section 6): exit 2, a message naming the problem and where,
never a traceback, and no output file left behind.

In-process through drake_dcg.cli.main; nothing here plans or simulates except the one
conflicting-set case, which fails before the solver runs.
"""
import io
import json
import shutil
from pathlib import Path

import pytest

from drake_dcg.cli import main
from drake_dcg.resources import default_model_dir

HEAD = "robot: mobile_manipulator\nrobot_pose: [0.0, 0.0, 0.0]\nworkspace: [-6, 6, -6, 6]\n"
GOOD_OBJECT = "  - {name: a, type: box, pose: [2, 1, 0]}\n"


def objects(body: str) -> str:
    return HEAD + "objects:\n" + body


def constraint(**over) -> dict:
    c = {"relation": "proximity", "parent": "base", "child": "red_box", "window": "terminal",
         "expression": "active"}
    c.update(over)
    return c


def bad_input(capsys, argv, *words):
    """Run argv, expect exit 2 and a clean stderr naming every word; return stderr."""
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, f"exit {rc}, stderr: {err}"
    assert "Traceback" not in err
    assert err.startswith(f"drake-dcg {argv[0]}: error: "), err
    for w in words:
        assert w in err, f"{w!r} not in {err!r}"
    return err


# -- scenes --------------------------------------------------------------------
SCENES = {
    "empty": ("", ["a scene must be a mapping"]),
    "comment_only": ("# nothing here\n", ["a scene must be a mapping"]),
    "yaml_list": ("- a\n- b\n", ["a scene must be a mapping"]),
    "scalar": ("42\n", ["a scene must be a mapping"]),
    "bad_yaml": ("robot: [unclosed\nobjects: {\n", ["not valid YAML", "line 2"]),
    "tab_yaml": ("robot:\tmobile_manipulator\n\tobjects: []\n", ["not valid YAML", "line 1"]),
    "objects_mapping": (HEAD + "objects: {name: a}\n", ["'objects'", "must be a list"]),
    "objects_string": (HEAD + "objects: red_box\n", ["'objects'", "must be a list"]),
    "object_not_mapping": (objects("  - red_box\n"), ["objects[0]", "mapping"]),
    "pose_strings": (objects('  - {name: a, type: box, pose: ["2.0", "1.0", "0.0"]}\n'),
                     ["object 'a'", "'pose'", "numbers", "'2.0'"]),
    "size_string": (objects('  - {name: a, type: box, size: "0.4", pose: [2, 1, 0]}\n'),
                    ["object 'a'", "'size'", "3 numbers"]),
    "pose_booleans": (objects("  - {name: a, type: box, pose: [true, false, 0]}\n"),
                      ["object 'a'", "'pose'", "numbers"]),
    "zero_size": (objects("  - {name: a, type: box, size: [0, 0.4, 0.4], pose: [2, 1, 0]}\n"),
                  ["object 'a'", "'size'", "positive"]),
    "negative_size": (objects("  - {name: a, type: box, size: [-1, 0.4, 0.4], pose: [2, 1, 0]}\n"),
                      ["object 'a'", "'size'", "positive"]),
    "pose_length_2": (objects("  - {name: a, type: box, pose: [2, 1]}\n"), ["object 'a'", "'pose'", "3 numbers"]),
    "unknown_robot": ("robot: spot\nrobot_pose: [0, 0, 0]\nobjects:\n" + GOOD_OBJECT,
                      ["'robot'", "unknown robot 'spot'", "mobile_manipulator"]),
    "duplicate_name": (objects(GOOD_OBJECT + "  - {name: a, type: box, pose: [-2, 1, 0]}\n"),
                       ["duplicate name 'a'"]),
    "unknown_top_key": (HEAD + "gravity: 9.8\nobjects:\n" + GOOD_OBJECT, ["unknown key 'gravity'"]),
    "unknown_object_key": (objects("  - {name: a, type: box, pose: [2, 1, 0], weight: 3}\n"),
                           ["object 'a'", "unknown key 'weight'"]),
    "unknown_type": (objects("  - {name: a, type: spaceship, pose: [2, 1, 0]}\n"),
                     ["object 'a'", "'type'", "spaceship"]),
    "unknown_colour": (objects("  - {name: a, type: box, color: octarine, pose: [2, 1, 0]}\n"),
                       ["object 'a'", "'color'", "octarine"]),
    "bad_name": (objects("  - {name: Red-Box, type: box, pose: [2, 1, 0]}\n"), ["'name'", "Red-Box"]),
    "missing_name": (objects("  - {type: box, pose: [2, 1, 0]}\n"), ["objects[0]", "'name' is missing"]),
    "missing_pose": (objects("  - {name: a, type: box}\n"), ["object 'a'", "'pose' is missing"]),
    "missing_type": (objects("  - {name: a, pose: [2, 1, 0]}\n"), ["object 'a'", "'type' is missing"]),
    "overlaps_robot": (objects("  - {name: a, type: box, pose: [0, 0, 0]}\n"), ["object 'a'", "overlaps the robot"]),
    "objects_overlap": (objects(GOOD_OBJECT + "  - {name: b, type: box, pose: [2.1, 1, 0]}\n"),
                        ["object 'b'", "overlaps object 'a'"]),
    "workspace_inverted": ("robot: mobile_manipulator\nrobot_pose: [0, 0, 0]\nworkspace: [6, -6, 6, -6]\n"
                           "objects:\n" + GOOD_OBJECT, ["'workspace'", "min < max"]),
    "workspace_short": ("robot: mobile_manipulator\nrobot_pose: [0, 0, 0]\nworkspace: [-6, 6]\n"
                        "objects:\n" + GOOD_OBJECT, ["'workspace'", "4 numbers"]),
}


@pytest.mark.parametrize("name", sorted(SCENES))
def test_malformed_scene_is_refused_naming_file_and_field(tmp_path, capsys, name):
    text, words = SCENES[name]
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    err = bad_input(capsys, ["scene", str(path)], str(path), *words)
    if name not in ("bad_yaml", "tab_yaml"):
        assert len(err.strip().splitlines()) == 1, err


def test_malformed_scene_is_refused_by_ground_and_run_before_any_work(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text(SCENES["unknown_type"][0])
    out = tmp_path / "out.json"
    bad_input(capsys, ["ground", "go to the box", "--scene", str(path), "--json", str(out)], "spaceship")
    bad_input(capsys, ["run", "go to the box", "--scene", str(path), "--json", str(out)], "spaceship")
    assert not out.exists()


def test_missing_scene_file_and_directory_are_named(tmp_path, capsys):
    missing = tmp_path / "nope.yaml"
    bad_input(capsys, ["scene", str(missing)], str(missing), "scene file not found")
    bad_input(capsys, ["scene", "no_such_shipped_scene"], "no_such_shipped_scene", "not found")
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    bad_input(capsys, ["scene", str(folder)], str(folder), "is a folder")
    bad_input(capsys, ["run", "go to the red box", "--scene", str(folder)], "is a folder")
    under_a_file = tmp_path / "afile"
    under_a_file.write_text("x")
    bad_input(capsys, ["scene", str(under_a_file / "s.yaml")], "cannot read scene file")


def test_malformed_scene_writes_no_scene_json(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("")
    out = tmp_path / "scene.json"
    bad_input(capsys, ["scene", str(path), "--json", str(out)])
    assert not out.exists()
    bad_input(capsys, ["scene", str(path), "--json", "-"])
    assert capsys.readouterr().out == ""


# -- instructions --------------------------------------------------------------
INSTRUCTIONS = {
    "": ["empty"],
    "   ": ["empty"],
    "\t\n": ["empty"],
    "!!!": ["empty"],
    " ".join(["the"] * 41): ["41 words", "at most 40"],
    "go to the red box 3 times": ['"3"', "word 6", "without a unit"],  # SPEC 8.1
    "42": ['"42"', "without a unit"],
    "florp the glorp": ['unknown word "florp"', "word 1"],
    "gehe zur roten Kiste": ['unknown word "gehe"'],
    "make me a sandwich": ['unknown word "make"'],
    "go to the red box with your elbow": ['unknown word "elbow"', "word 8"],
    "go": ['"go"', "ends too early"],
    "go to the red box and": ["ends too early", '"go to the red box" alone'],
    "don't face the red box": ['"don\'t"', "not supported"],  # SPEC 8.4: other negations exit 2
}
# Grammatical, but nothing to ground (SPEC 8.4): exit 2 from the grounding commands.
GROUND_ONLY = {
    "go to it": ["'it'", "refers to nothing"],
    "don't touch the red box": ["no goal understood"],
}


@pytest.mark.parametrize("text", sorted(GROUND_ONLY))
def test_grammatical_instruction_with_nothing_to_ground_exits_2(capsys, text):
    err = bad_input(capsys, ["ground", text], *GROUND_ONLY[text])
    assert len(err.strip().splitlines()) == 1, err


def test_a_bare_object_phrase_is_no_parse_but_ground_goes_to_it(capsys):
    # the grammar alone: an opening NP without its sentence; `ground` reads it as "go to" it (SPEC 9.4)
    bad_input(capsys, ["parse", "the red box"], "ends too early", "begin with a verb")
    assert main(["ground", "the red box", "-q"]) == 0


@pytest.mark.parametrize("command", ["parse", "ground"])
@pytest.mark.parametrize("text", sorted(INSTRUCTIONS))
def test_bad_instruction_exits_2_naming_the_word(capsys, command, text):
    err = bad_input(capsys, [command, text], *INSTRUCTIONS[text])
    assert len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("text, words, key", [
    ("go to the box", ["question: Which box do you mean: 1 the", "red box", "green box"], "question"),
    ("go to the purple cone", ["'the purple cone'", "fits no object"], "refused"),
    ("go to the red box near the table", ["'the table'", "fits no object"], "refused"),
])
def test_missing_or_ambiguous_referent_is_not_guessed(tmp_path, capsys, text, words, key):
    out = tmp_path / "g.json"
    rc = main(["ground", text, "--json", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err and all(w in err for w in words), err
    rec = json.loads(out.read_text())  # SPEC 9.7: the question or the refusal, never a set
    assert set(rec) == {"schema_version", "instruction", key} and rec["schema_version"] == 3


def test_refused_instruction_writes_the_refused_record_whole(tmp_path, capsys):
    out = tmp_path / "old.json"
    out.write_text('{"old": 1}')
    bad_input(capsys, ["ground", "florp", "--json", str(out)], "florp")
    rec = json.loads(out.read_text())  # SPEC 9.7 replaces section 6's "nothing on exit 2"
    assert rec["refused"]["kind"] == "unknown-word" and "florp" in rec["refused"]["message"]


def test_run_asks_about_an_ambiguous_instruction_and_writes_no_replay_or_plot(tmp_path, capsys):
    files = [tmp_path / "r.json", tmp_path / "r.html", tmp_path / "r.png"]
    assert main(["run", "go to the box", "--json", str(files[0]), "--html", str(files[1]),
                 "--plot", str(files[2])]) == 2
    assert "question: Which box do you mean" in capsys.readouterr().err
    assert "question" in json.loads(files[0].read_text())
    assert not files[1].exists() and not files[2].exists()


def test_run_needs_an_instruction_or_constraints(capsys):
    bad_input(capsys, ["run", "--no-sim"], "INSTRUCTION", "--constraints")


def test_argparse_errors_exit_2(capsys):
    for argv in (["parse"], ["parse", "go", "-k"], ["corpus", "generate", "D", "--out", "x.jsonl"],
                 ["corpus", "generate", "A"], ["run", "go to the red box", "--replan", "abc"],
                 ["bench", "nope"]):
        with pytest.raises(SystemExit) as e:
            main(argv)
        assert e.value.code == 2
        assert "error:" in capsys.readouterr().err


# -- models --------------------------------------------------------------------
@pytest.fixture
def model_copy(tmp_path):
    def make(name):
        folder = tmp_path / name
        shutil.copytree(default_model_dir(), folder)
        return folder
    return make


def _drop_sha(folder: Path) -> None:
    doc = json.loads((folder / "model.json").read_text())
    doc.pop("weights_sha256", None)
    (folder / "model.json").write_text(json.dumps(doc))


def _edit_meta(folder: Path, edit) -> None:
    doc = json.loads((folder / "model.json").read_text())
    edit(doc)
    (folder / "model.json").write_text(json.dumps(doc))


def test_missing_empty_or_file_model_folder(tmp_path, capsys):
    missing = tmp_path / "nope"
    bad_input(capsys, ["ground", "go to the red box", "--model", str(missing)], str(missing), "not found")
    empty = tmp_path / "empty"
    empty.mkdir()
    bad_input(capsys, ["ground", "go to the red box", "--model", str(empty)], "model.json", "missing")
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    bad_input(capsys, ["ground", "go to the red box", "--model", str(a_file)], str(a_file), "not found")
    bad_input(capsys, ["eval", "cases.jsonl", "--model", str(missing)], "not found")
    bad_input(capsys, ["shell", "--model", str(missing)], "not found")


@pytest.mark.parametrize("damage, words", [
    ("model_json_garbage", ["model.json", "not valid JSON"]),
    ("model_json_list", ["model.json", "expected a JSON object"]),
    ("model_json_empty_object", ["model.json", "format_version"]),
    ("model_json_missing", ["model.json", "missing"]),
    ("weights_missing", ["weights.npz", "missing"]),
    ("weights_truncated", ["weights.npz", "damaged", "sha256"]),
    ("weights_garbage", ["weights.npz", "damaged"]),
    ("weights_truncated_no_sha", ["weights.npz", "not a readable npz"]),
    ("weights_wrong_shape_no_sha", ["weights.npz", "W_NP", "shape"]),
    ("weights_wrong_keys_no_sha", ["weights.npz", "'W_NP'", "missing"]),
    ("unknown_kind", ["model.json", "unknown model kind 'transformer'"]),
    ("no_vocabulary", ["model.json", "vocabulary"]),
])
def test_damaged_model_is_refused_naming_the_file(model_copy, capsys, damage, words):
    import numpy as np

    m = model_copy(damage)
    meta, weights = m / "model.json", m / "weights.npz"
    if damage == "model_json_garbage":
        meta.write_text("{not json")
    elif damage == "model_json_list":
        meta.write_text("[1, 2]")
    elif damage == "model_json_empty_object":
        meta.write_text("{}")
    elif damage == "model_json_missing":
        meta.unlink()
    elif damage == "weights_missing":
        weights.unlink()
    elif damage.startswith("weights_truncated"):
        blob = weights.read_bytes()
        weights.write_bytes(blob[: len(blob) // 2])
    elif damage == "weights_garbage":
        weights.write_bytes(bytes(range(256)) * 4)
    elif damage == "weights_wrong_shape_no_sha":
        arrays = dict(np.load(weights))
        np.savez(weights, **{k: v[: max(1, len(v) // 2)] for k, v in arrays.items()})
    elif damage == "weights_wrong_keys_no_sha":
        np.savez(weights, foo=np.zeros(3))
    elif damage == "unknown_kind":
        _edit_meta(m, lambda d: d.__setitem__("kind", "transformer"))
    elif damage == "no_vocabulary":
        _edit_meta(m, lambda d: d.pop("vocabulary"))
    if damage.endswith("_no_sha"):
        _drop_sha(m)
    out = m.parent / "out.json"
    bad_input(capsys, ["ground", "go to the red box", "--model", str(m), "--json", str(out)], *words)
    assert not out.exists()


# -- --constraints files ---------------------------------------------------------
CONSTRAINT_FILES = {
    "malformed": ('[{"relation": ', ["not valid JSON"]),
    "empty_file": ("", ["not valid JSON"]),
    "object_not_list": ('{"relation": "proximity"}', ["expected a JSON list"]),
    "null": ("null", ["expected a JSON list"]),
    "spec_output_object": (json.dumps({"constraints": [constraint()]}), ["expected a JSON list"]),
    "list_of_strings": ('["proximity"]', ["[0]", "must be an object"]),
    # a list of lists is a list of alternatives; a list mixing sets and constraints is not
    "mixed_list": (json.dumps([[constraint()], constraint()]), ["[0]", "must be an object"]),
    "unknown_relation": (json.dumps([constraint(relation="levitate")]), ["[0]", "unknown relation 'levitate'"]),
    "wrong_parent": (json.dumps([constraint(parent="elbow")]), ["[0]", "'proximity'", "not 'elbow'"]),
    "parent_of_other_relation": (json.dumps([constraint(relation="half_plane_x", parent="gripper")]),
                                 ["[0]", "'half_plane_x'", "not 'gripper'"]),
    "unknown_child": (json.dumps([constraint(child="purple_cow")]), ["'purple_cow'", "not in the scene", "red_box"]),
    "second_is_bad": (json.dumps([constraint(), constraint(window="sometimes")]),
                      ["[1]", "unknown window 'sometimes'"]),
    "bad_expression": (json.dumps([constraint(expression="maybe")]), ["[0]", "unknown expression 'maybe'"]),
}


@pytest.mark.parametrize("name", sorted(CONSTRAINT_FILES))
def test_bad_constraints_file_is_refused_before_planning(tmp_path, capsys, name):
    text, words = CONSTRAINT_FILES[name]
    path = tmp_path / f"{name}.json"
    path.write_text(text)
    out = tmp_path / "run.json"
    err = bad_input(capsys, ["run", "--constraints", str(path), "--no-sim", "--json", str(out)], str(path), *words)
    assert len(err.strip().splitlines()) == 1, err
    assert not out.exists()


def test_missing_constraints_file_is_named(tmp_path, capsys):
    missing = tmp_path / "my_set.json"
    bad_input(capsys, ["run", "--constraints", str(missing), "--no-sim"], str(missing), "not found")


def test_conflicting_constraints_exit_3_naming_both_and_write_the_record(tmp_path, capsys):
    path = tmp_path / "c.json"
    path.write_text(json.dumps([constraint(), constraint(expression="inverted")]))
    out = tmp_path / "run.json"
    assert main(["run", "--constraints", str(path), "--no-sim", "--json", str(out)]) == 3
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    assert "within 0.8 m of red_box" in captured.out and "at least 2.0 m from red_box" in captured.out
    data = json.loads(out.read_text())
    assert data["plan"]["success"] is False and "contradict" in data["plan"]["message"]
    assert len(data["conflicts"]) == 1 and len(data["conflicts"][0]) == 2


# -- other subcommands -------------------------------------------------------------
def test_train_on_a_missing_corpus_is_named(tmp_path, capsys):
    missing = tmp_path / "corpus.jsonl"
    bad_input(capsys, ["train", str(missing), "--out", str(tmp_path / "m")], str(missing), "not found")
    assert not (tmp_path / "m").exists()


def test_eval_with_a_damaged_model_writes_no_report(tmp_path, capsys):
    cases = tmp_path / "cases.jsonl"
    cases.write_text('{"id": "a", "scene": {"objects": [{"name": "b", "type": "box", "pose": [2, 0, 0]}]}, '
                     '"instruction": "go to the box", "constraints": []}\n')
    empty = tmp_path / "model"
    empty.mkdir()
    out = tmp_path / "report.json"
    bad_input(capsys, ["eval", str(cases), "--model", str(empty), "--json", str(out)], "model.json")
    assert not out.exists()


def test_shell_with_a_bad_scene_exits_2(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("- a\n")
    bad_input(capsys, ["shell", "--scene", str(path)], str(path), "mapping")


def test_shell_survives_garbage_lines(monkeypatch, capsys):
    lines = ["", "   ", "!!!", ":", "::", ":run", ":auto maybe", ":scene extra", "x" * 5000,
             " ".join(["go"] * 100), "florp the glorp", "go to the box", "go to the purple cone",
             "don't go", "\x00\x01\x02", "\x1b[31mred", ":quit"]
    monkeypatch.setattr("sys.stdin", io.StringIO("\n".join(lines) + "\n"))
    assert main(["shell"]) == 0
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err + captured.out
    out = captured.out
    assert "unknown command :;" in out and "unknown command :scene extra" in out
    assert "nothing grounded yet" in out
    assert 'unknown word "florp"' in out
    assert "at most 40 are accepted" in out
    assert "question: Which" in out and "fits no object" in out  # SPEC 9.7: several fit: a question


def test_bad_user_lexicon_is_named(tmp_path, capsys, monkeypatch):
    bad = tmp_path / "lex.yaml"
    bad.write_text("- a\n")
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(bad))
    bad_input(capsys, ["parse", "go to the red box"], str(bad), "must be a mapping")
    missing = tmp_path / "nope.yaml"
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(missing))
    bad_input(capsys, ["parse", "go to the red box"], str(missing), "cannot read lexicon")


def test_eval_of_an_empty_cases_file_is_refused(tmp_path, capsys):
    cases = tmp_path / "cases.jsonl"
    cases.write_text("\n")
    bad_input(capsys, ["eval", str(cases)], "no cases")


# -- files that cannot be read, outputs that cannot be written, odd numbers -------
def test_every_typed_library_error_exits_2(tmp_path, capsys):
    bad = tmp_path / "c.jsonl"
    bad.write_text("[1, 2]\n")
    bad_input(capsys, ["eval", str(bad)], "c.jsonl:1", "JSON object")
    bad_input(capsys, ["eval", str(tmp_path / "none.jsonl")], "not found")
    bad_input(capsys, ["experiment", "nope", "--out", str(tmp_path / "x")], "unknown experiment 'nope'")
    bad_input(capsys, ["corpus", "generate", "A", "--out", str(tmp_path / "c.jsonl"), "--scenes", "0", "-q"],
              "positive")
    empty = tmp_path / "empty.jsonl"
    empty.write_text("\n")
    bad_input(capsys, ["train", str(empty), "--out", str(tmp_path / "m"), "-q"], "empty")


def test_a_bad_constraint_in_a_case_is_named_once(tmp_path, capsys):
    bad = tmp_path / "c.jsonl"
    bad.write_text('{"id": "a", "scene": {"objects": []}, "instruction": "x", '
                   '"constraints": [{"relation": "proximity", "child": "b"}]}\n')
    err = bad_input(capsys, ["eval", str(bad)], "constraints[0]", "'parent' is missing")
    assert err.count("c.jsonl:1") == 1


def test_binary_files_and_folders_as_inputs(tmp_path, capsys):
    binary = tmp_path / "b.yaml"
    binary.write_bytes(b"\xff\xfe\x00\x81garbage")
    bad_input(capsys, ["scene", str(binary)], "not UTF-8")
    bad_input(capsys, ["eval", str(binary)], "not UTF-8")
    bad_input(capsys, ["run", "--constraints", str(binary), "--no-sim"], "not UTF-8")
    bad_input(capsys, ["run", "--constraints", str(tmp_path), "--no-sim"], "is a folder")
    bad_input(capsys, ["eval", str(tmp_path)], "is a folder")


@pytest.mark.parametrize("flag, dest", [("--json", "/proc/x.json"), ("--json", "{file}/x.json"),
                                         ("--json", "{dir}"), ("--plot", "{dir}/p.json"),
                                         ("--html", "{file}/r.html")])
def test_unwritable_outputs_are_refused_before_any_work(tmp_path, capsys, flag, dest):
    afile = tmp_path / "afile"
    afile.write_text("x")
    dest = dest.format(file=afile, dir=tmp_path)
    bad_input(capsys, ["run", "go to the red box", flag, dest], flag)
    assert list(tmp_path.iterdir()) == [afile]


def test_html_needs_the_simulation_and_replan_needs_a_sane_period(capsys):
    bad_input(capsys, ["run", "go to the red box", "--no-sim", "--html", "r.html"], "--no-sim")
    for period in ("-1", "0", "nan", "0.001"):
        bad_input(capsys, ["run", "go to the red box", "--replan", period], "--replan")


@pytest.mark.parametrize("field, value", [("pose", "[.inf, 1, 0]"), ("pose", "[2, 1, .inf]"),
                                          ("velocity", "[.nan, 0]"), ("size", "[.nan, 1, 1]")])
def test_non_finite_numbers_in_a_scene_are_named(tmp_path, capsys, field, value):
    obj = {"pose": "[2, 1, 0]", field: value}
    body = ", ".join(f"{k}: {v}" for k, v in obj.items())
    path = tmp_path / "s.yaml"
    path.write_text(objects(f"  - {{name: a, type: box, {body}}}\n"))
    bad_input(capsys, ["scene", str(path)], f"'{field}'", "finite")


def test_robot_outside_the_workspace_is_refused(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("robot_pose: [50, 0, 0]\nworkspace: [-6, 6, -6, 6]\nobjects: []\n")
    bad_input(capsys, ["scene", str(path)], "'robot_pose'", "outside the workspace")


@pytest.mark.parametrize("text, word", [("go to the 蓝 box", "蓝"), ("go to the rëd box", "rëd"),
                                        ("go to the красный box", "красный")])  # an emoji is goal-free (SPEC 9.4, ignored)
def test_words_of_other_scripts_are_named_whole(capsys, text, word):
    bad_input(capsys, ["ground", text], f'"{word}"', "word 4")


def test_parse_k_must_be_positive(capsys):
    with pytest.raises(SystemExit) as e:
        main(["parse", "go to the box", "-k", "0"])
    assert e.value.code == 2
    assert "at least 1" in capsys.readouterr().err


def test_a_model_with_non_finite_weights_is_refused(tmp_path, capsys):
    import numpy as np

    model = tmp_path / "model"
    shutil.copytree(default_model_dir(), model)
    arrays = dict(np.load(model / "weights.npz"))
    key = sorted(arrays)[0]
    arrays[key] = np.full_like(arrays[key], np.nan)
    np.savez(model / "weights.npz", **arrays)
    doc = json.loads((model / "model.json").read_text())
    for k in [k for k in doc if "sha" in k or "digest" in k]:
        doc.pop(k)
    (model / "model.json").write_text(json.dumps(doc))
    err = bad_input(capsys, ["ground", "go to the red box", "--model", str(model)])
    assert "weights" in err or "sha" in err or "digest" in err
