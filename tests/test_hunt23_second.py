"""Issue 23, the second hunt (items 6-11, 13-16): wrong diagnoses, a side said from where the robot
is, a decimal comma, and what the command line says about what it did."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from drake_dcg.cli import main

REPO = Path(__file__).resolve().parents[1]


def _ground(capsys, instruction: str, *extra: str) -> tuple[int, str, str]:
    capsys.readouterr()
    rc = main(["ground", instruction, *extra])
    out, err = capsys.readouterr()
    return rc, out, err


def _explicit(out: str) -> list[str]:
    return [line.strip() for line in out.splitlines()
            if line.startswith("   ") and "never touching" not in line and line.strip()[:4].replace(".", "").isdigit()]


# -- 6: "go around X" / "go left of X" name a landmark: never "without a landmark" ----------------
@pytest.mark.parametrize("instruction, named", [
    ("go around the red box", '"around the"'),
    ("drive round the red box", '"round the"'),
    ("go left of the red box", '"go left of"'),
    ("move right of the blue crate", '"move right of"'),
])
def test_going_around_or_left_of_an_object_is_refused_naming_the_words_not_as_moving_without_a_landmark(
        capsys, instruction, named):
    rc, out, err = _ground(capsys, instruction)
    assert rc == 2 and out == ""
    assert "without a landmark" not in err
    assert named in err and "Traceback" not in err
    # the user hears the wordings that do have a meaning (SPEC 9.1, 9.3)
    assert "pass left of" in err and ("behind" in err or "to the left of" in err)


def test_around_before_a_place_changes_nothing(capsys, tmp_path):
    """SPEC 9.5: "(a)round" before a place changes nothing, with "to" or without it."""
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert _ground(capsys, "go around the back of the red box", "--json", str(a))[0] == 0
    assert _ground(capsys, "go to the back of the red box", "--json", str(b))[0] == 0
    assert json.loads(a.read_text())["constraints"] == json.loads(b.read_text())["constraints"]


def test_a_landmarkless_around_and_a_stated_distance_keep_their_readings(capsys):
    rc, _, err = _ground(capsys, "go around")
    assert rc == 2 and "without a landmark" in err
    rc, out, _ = _ground(capsys, "go around 2 m from the red box")  # SPEC 8.1: "about 2 m"
    assert rc == 0 and "1.75 m from red_box" in out


# -- 7: "the far side of X" is behind X as the robot sees it (SPEC 9.1's viewer back) -------------
@pytest.mark.parametrize("instruction, child, side", [
    ("go to the far side of the blue crate", "blue_crate", "back"),
    ("go to the other side of the red box", "red_box", "back"),
    ("go to the near side of the blue crate", "blue_crate", "front"),
    ("drive round to the far side of the yellow chair", "yellow_chair", "back"),  # fronted: still as seen
])
def test_the_far_side_of_an_object_is_its_back_as_seen_from_the_robot(capsys, tmp_path, instruction, child, side):
    out_json = tmp_path / "g.json"
    rc, out, err = _ground(capsys, instruction, "--json", str(out_json))
    assert rc == 0, err
    sides = [c for c in json.loads(out_json.read_text())["constraints"] if c["relation"] == "side"]
    assert [(c["child"], c["side"], c["frame"], c["window"]) for c in sides] == [(child, side, "viewer", "terminal")]


def test_the_far_side_and_behind_as_seen_are_the_same_set(capsys, tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert _ground(capsys, "go to the far side of the blue crate", "--json", str(a))[0] == 0
    assert _ground(capsys, "go behind the blue crate as you see it", "--json", str(b))[0] == 0
    assert json.loads(a.read_text())["constraints"] == json.loads(b.read_text())["constraints"]


# -- 8: "X and not Y" is an exception like "X, not Y" (SPEC 9.4), not a sentence that ends early --
def test_and_not_the_blue_one_drops_the_negated_object_and_says_so(capsys):
    rc, out, err = _ground(capsys, "go to the red box and not the blue one")
    assert rc == 0, err
    assert "ends too early" not in err
    assert _explicit(out) == ["1.00  base within 0.8 m of red_box at the end"]
    assert "'the blue one' is blue_crate, not the object meant: left out" in err


def test_and_not_naming_the_object_asked_for_is_refused_naming_it(capsys):
    rc, out, err = _ground(capsys, "go to the red box and not the red one")
    assert rc == 2 and out == ""
    assert '"not the red one" describes red_box' in err and "ends too early" not in err


# -- 9: a comma in a number is never read as another number: a decimal comma before a unit with
# one or two digits after it is read as the decimal point, reported (learners' English, issue 21);
# "1,500" (a thousands separator or a decimal?) is refused naming the comma
@pytest.mark.parametrize("instruction, typed", [
    ("go within 1,5 m of the yellow chair", "1,5"),
    ("go within 1,5m of the yellow chair", "1,5m"),
])
def test_a_decimal_comma_before_a_unit_is_read_and_reported(capsys, instruction, typed):
    rc, out, err = _ground(capsys, instruction)
    assert rc == 0 and "within 1.5 m of yellow_chair" in out
    assert f"read '{typed}' as '{typed.replace(',', '.')}'" in out + err


@pytest.mark.parametrize("instruction, typed, suggested", [
    ("go within 1,500 cm of the yellow chair", "1,500", '"1500"'),
])
def test_a_number_with_a_comma_is_refused_naming_the_comma(capsys, instruction, typed, suggested):
    rc, out, err = _ground(capsys, instruction)
    assert rc == 2 and out == ""
    assert f'"{typed}" (word 3) has a comma in it' in err and suggested in err
    assert "without a unit" not in err and "unknown word" not in err


def test_a_comma_between_words_and_numbers_still_separates(capsys):
    rc, out, _ = _ground(capsys, "go to the red box,then face the yellow chair")
    assert rc == 0 and "stage 2" in out
    rc, _, err = _ground(capsys, "go to the red box, 1, 2")  # two numbers, not "1,2"
    assert rc == 2 and '"1" (word 6) is a number without a unit' in err


# -- 10: the structure's alternatives carry the numbers of the sets printed below it --------------
def _numbered_sets(out: str) -> dict[int, list[str]]:
    sets, current = {}, None
    for line in out.splitlines():
        if line.startswith("alternative ") and " of " in line:
            current = int(line.split()[1])
            sets[current] = []
        elif current is not None and line.startswith("   ") and "never touching" not in line:
            sets[current].append(line)
    return sets


def _structure_blocks(out: str) -> dict[int, list[str]]:
    text = out.split("structure:\n", 1)[1]
    blocks, current = {}, None
    for line in text.splitlines():
        if not line.startswith("  "):
            break
        head = line.strip()
        if head.startswith("alternative") and head.endswith(":"):
            current = [int(n) for n in head.split(" ", 1)[1][:-1].split(", ")]
            for n in current:
                blocks[n] = []
        elif current is not None:
            for n in current:
                blocks[n].append(head)
    return blocks


@pytest.mark.parametrize("instruction", [
    "touch the red box or go to the chair",        # the second choice is the more probable set
    "go to the chair or the red box, then face the blue crate",
    "go to a box, then face the chair or the blue crate",  # one choice gives several sets
])
def test_the_structure_numbers_its_alternatives_as_the_sets_below(capsys, instruction):
    rc, out, err = _ground(capsys, instruction)
    assert rc == 0, err
    sets, blocks = _numbered_sets(out), _structure_blocks(out)
    assert sorted(blocks) == sorted(sets) == list(range(1, len(sets) + 1))
    objects = {"red box": "red_box", "chair": "yellow_chair", "blue crate": "blue_crate"}
    for n, lines in blocks.items():
        for line in lines:  # every object a stage of the structure names is in the set numbered alike
            for words, name in objects.items():
                if line.endswith(words):
                    assert any(name in c for c in sets[n]), (n, line, sets[n])


# -- 11, 14: `run` says what it did: exit 5 with the run's own outcome named, "planned" with --no-sim
@pytest.fixture()
def red_box_set(tmp_path) -> Path:
    path = tmp_path / "set.json"
    path.write_text(json.dumps([{"relation": "proximity", "parent": "base", "child": "red_box"}]))
    return path


def test_run_whose_json_cannot_be_written_says_exit_5_not_exit_0(capsys, tmp_path, monkeypatch, red_box_set):
    import errno

    def full_disk(obj, dest, what="--json"):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("drake_dcg.cli.run.write_json", full_disk)
    capsys.readouterr()
    rc = main(["run", "--constraints", str(red_box_set), "--no-sim", "--json", str(tmp_path / "r.json")])
    err = capsys.readouterr().err
    assert rc == 5
    assert "exit 5" in err and "exit 0" not in err and "the run itself finished: done" in err
    assert f"could not write --json {tmp_path / 'r.json'}: No space left on device" in err


def test_run_no_sim_says_planned_not_executed(capsys, red_box_set):
    capsys.readouterr()
    rc = main(["run", "--constraints", str(red_box_set), "--no-sim"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "executed" not in out and "planned, not simulated:" in out and "planned motion satisfies" in out


# -- 16: folders an output needs are created and said ---------------------------------------------
def test_a_json_in_a_missing_folder_is_written_and_the_created_folder_said(capsys, tmp_path):
    dest = tmp_path / "new" / "deeper" / "g.json"
    rc, _, err = _ground(capsys, "go to the red box", "-q", "--json", str(dest))
    assert rc == 0 and json.loads(dest.read_text())["constraints"]
    assert f"created the folder {tmp_path / 'new'} for --json {dest}" in err
    rc, _, err = _ground(capsys, "go to the red box", "-q", "--json", str(tmp_path / "new" / "h.json"))
    assert rc == 0 and "created the folder" not in err  # nothing new: nothing said


def test_a_refused_instruction_creates_no_folder(capsys, tmp_path):
    rc, _, _ = _ground(capsys, "go to the red box", "--json", str(tmp_path / "a" / "g.json"), "--scene", "nowhere.yaml")
    assert rc == 2 and not (tmp_path / "a").exists()


# -- 13: the README says once, at the top, where its commands run; every file they name is there --
def test_the_readme_says_at_the_top_that_its_commands_run_in_the_checkout():
    import re

    text = (REPO / "README.md").read_text(encoding="utf-8")
    top = text.split("```", 1)[0]
    assert "checkout's top folder" in top and "tests/data/" in top
    assert text.count("run from the checkout") == 0  # said once, where a newcomer starts reading
    named = set(re.findall(r"(?<![\w/])((?:tests|sdf|docs|tutorials|models)/[\w./-]+\.(?:yaml|jsonl|py|png|md))", text))
    assert named and all((REPO / p).is_file() for p in named), sorted(p for p in named if not (REPO / p).is_file())


# -- replays: Meshcat's grid, drawn in the floor's plane, showed as stripes in headless Chromium -----
def test_a_framed_replay_hides_meshcat_grid_and_keeps_the_camera_on_the_goal():
    from drake_dcg.resources import default_scene_path
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.symbols import Constraint
    from drake_dcg.viz import frame_scene, replay_camera
    from drake_dcg.world import WorldModel

    class Recorder:
        def __init__(self):
            self.calls = []

        def SetCameraPose(self, camera, target):
            self.calls.append(("camera", tuple(camera), tuple(target)))

        def SetProperty(self, path, name, value):
            self.calls.append(("property", path, name, value))

    world = WorldModel.from_scene(load_scene(default_scene_path()))
    cs = [Constraint("proximity", "base", "red_box")]
    meshcat = Recorder()
    frame_scene(meshcat, world, cs)
    assert ("property", "/Grid", "visible", False) in meshcat.calls
    camera, target = replay_camera(world, cs)
    assert ("camera", tuple(camera), tuple(target)) in meshcat.calls


# -- 15: a verb shared by conjoined places is one word in the trace, not "go go to ..." -------------
@pytest.mark.parametrize("instruction", [
    "go to the red box and to the green box",
    "go near the red box, near the green box and near the yellow chair",
    "drive to the red box and to the blue crate and face the yellow chair",
])
def test_the_grounding_trace_shows_a_shared_verb_once(capsys, instruction):
    import re

    rc, out, err = _ground(capsys, instruction)
    assert rc == 0, err
    traced = [line.split("'")[1] for line in out.splitlines() if line.startswith("  VP ")]
    assert traced
    for text in traced:
        assert not re.search(r"\b(\w+) \1\b", text), text
    assert any(text.replace(",", "") == instruction.replace(",", "") for text in traced)  # the whole VP as typed


def test_the_trace_names_a_sides_face_and_frame(capsys):
    rc, out, _ = _ground(capsys, "go to the left of the red box and to the right of the red box")
    assert rc == 0
    assert "side(base, red_box, left, viewer, terminal, active)" in out
    assert "side(base, red_box, right, viewer, terminal, active)" in out
    rc, out, _ = _ground(capsys, "go behind the yellow chair")
    assert rc == 0 and "side(base, yellow_chair, back, object, terminal, active)" in out
