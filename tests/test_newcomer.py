"""Issue 23, "the newcomer's first day": what a new user met in the README, the docs, the
help texts, the plots, the replays and the diagram API."""
from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

import numpy as np
import pytest

from drake_dcg.cli import main

REPO = Path(__file__).resolve().parents[1]
FREEFORM = REPO / "tests" / "data" / "cases" / "freeform.jsonl"


# -- README and CI ---------------------------------------------------------------------------------
def _first_block() -> list[str]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    block = text.split("```bash\n", 1)[1].split("```", 1)[0]
    return [line for line in block.splitlines() if line.strip()]


def _venv(line: str) -> str:
    return re.match(r"python3 -m venv (\S+) &&", line).group(1)


def test_the_readme_commands_use_separate_virtual_environments_and_the_ci_runs_the_second():
    first, second = _first_block()[:2]
    assert "pip install ." in first and "drake-dcg run" in first and "--plot run.png --html replay.html" in first
    assert "pip install -e '.[test]'" in second and "pytest" in second
    assert _venv(first) != _venv(second)  # neither changes what the other installed
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    assert f"python3 -m venv {_venv(second)} && {_venv(second)}/bin/pip install -q -e '.[test]'" in ci


def test_what_the_readme_writes_is_ignored_by_git():
    patterns = {line.strip() for line in (REPO / ".gitignore").read_text().splitlines()}
    first, second = _first_block()[:2]
    for needed in ("/run.png", "/replay.html", f"{_venv(first)}/", f"{_venv(second)}/"):
        assert needed in patterns, needed


def test_the_readme_gives_one_duration_for_experiment_all_and_a_realistic_test_time():
    text = (REPO / "README.md").read_text(encoding="utf-8")
    assert "a few minutes" not in text and "about 5 minutes" not in text and "tens of minutes" not in text
    lines = [line for line in text.splitlines() if "experiment all" in line]
    assert lines and all("about an hour" in line for line in lines[:1])
    assert "about an hour on two cores" in text and "fourteen minutes on two cores" in text


# -- help texts ------------------------------------------------------------------------------------
def _bench_parser(name: str, monkeypatch) -> argparse.ArgumentParser:
    """The parser `drake-dcg bench NAME` builds, caught before it parses anything."""
    caught = {}
    real = argparse.ArgumentParser.parse_args

    class Caught(Exception):
        pass

    def catch(self, args=None, namespace=None):
        if not caught.pop("past_the_cli", False):  # the first parser is drake-dcg's own
            caught["past_the_cli"] = True
            return real(self, args, namespace)
        caught["parser"] = self
        raise Caught

    monkeypatch.setattr(argparse.ArgumentParser, "parse_args", catch)
    with pytest.raises(Caught):
        main(["bench", name])
    monkeypatch.undo()
    return caught["parser"]


def test_every_benchmark_names_itself_and_documents_every_option(monkeypatch):
    from drake_dcg.cli.workflow import BENCHMARKS

    for name in BENCHMARKS:
        parser = _bench_parser(name, monkeypatch)
        assert parser.prog == f"drake-dcg bench {name}", name
        undocumented = [a.option_strings or a.dest for a in parser._actions
                        if not isinstance(a, argparse._HelpAction) and not a.help]
        assert not undocumented, (name, undocumented)


def test_experiment_help_lists_every_experiment(capsys):
    from drake_dcg.experiments import REGISTRY

    with pytest.raises(SystemExit):
        main(["experiment", "--help"])
    out = capsys.readouterr().out
    listed = out.split("experiments:", 1)[1].split("\n\n", 1)[0]
    assert [n.strip() for n in listed.replace("\n", " ").split(",")] == [*REGISTRY, "all"]


# -- a model's own words ---------------------------------------------------------------------------
LOCKER_WORDS = """format_version: 1
types:
  locker: {words: [locker], size: [0.8, 0.4, 1.2], shape: box}
colors:
  teal: [0.0, 0.5, 0.5, 1.0]
"""
LOCKER_SCENE = """robot: mobile_manipulator
robot_pose: [0, 0, 0]
objects:
  - {name: teal_locker, type: locker, color: teal, pose: [2.5, 1.0, 0]}
  - {name: red_box, type: box, color: red, pose: [1.5, -1.5, 0]}
"""


def test_a_models_lexicon_gives_the_scene_loader_its_types(tmp_path, capsys, monkeypatch):
    import os

    words, scene, model = tmp_path / "locker.yaml", tmp_path / "scene.yaml", tmp_path / "m"
    words.write_text(LOCKER_WORDS)
    scene.write_text(LOCKER_SCENE)
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(words))
    assert main(["train", str(FREEFORM), "--out", str(model), "-q"]) == 0
    monkeypatch.delenv("DRAKE_DCG_LEXICON")
    capsys.readouterr()
    assert main(["scene", str(scene)]) == 2  # the lexicon in use has no locker ...
    err = capsys.readouterr().err
    assert "unknown type 'locker'" in err and "docs/extending.md" in err  # ... and says how to add one
    out_json = tmp_path / "g.json"
    assert main(["ground", "go to the teal locker", "--model", str(model), "--scene", str(scene),
                 "--json", str(out_json), "-q"]) == 0  # ... the model's lexicon has
    ground = json.loads(out_json.read_text())
    assert {"relation": "proximity", "parent": "base", "child": "teal_locker", "window": "terminal",
            "expression": "active"}.items() <= ground["constraints"][0].items()
    assert main(["run", "go to the teal locker", "--model", str(model), "--scene", str(scene), "--no-sim",
                 "-q"]) == 0  # the plant builder knows the shape
    assert "DRAKE_DCG_LEXICON" not in os.environ  # the command's addition is gone afterwards
    assert main(["scene", str(scene)]) == 2


# -- docs ---------------------------------------------------------------------------------------------
def test_the_language_page_no_longer_calls_the_supported_words_unknown():
    text = (REPO / "docs" / "language.md").read_text(encoding="utf-8")
    assert '"on the left", "or", "it", "you"' not in text
    assert '"then" and the other sequence words stay out of scope' not in text
    assert "that\" standing alone as a pronoun, \"around D\"." not in text
    for instruction in ("go up to the red box", "go to the chair on the left", "go to the red box or the blue crate",
                        "go to the red box, then face it"):
        assert main(["ground", instruction, "-q"]) == 0, instruction


def test_the_extending_page_covers_a_word_a_type_a_verb_meaning_and_a_relation():
    text = (REPO / "docs" / "extending.md").read_text(encoding="utf-8")
    for heading in ("## A new word", "## A new object type", "## A new verb meaning", "## A new relation"):
        assert heading in text
    for path in re.findall(r"`(drake_dcg/[\w/]+\.(?:py|yaml))`", text):
        assert (REPO / path).is_file(), path
    assert (REPO / "docs" / "extending.md").name in (REPO / "docs" / "scenes.md").read_text()


def test_the_api_reference_is_generated_from_the_docstrings(tmp_path):
    import runpy

    make = runpy.run_path(str(REPO / "docs" / "make_api.py"))
    text = make["render"]()
    for name in ("ground_instruction(", "run_constraints(", "build_language_diagram(", "advance_until_done(",
                 "class `Constraint(", "load_scene("):
        assert name in text, name
    committed = (REPO / "docs" / "api.md").read_text(encoding="utf-8")
    assert committed.splitlines()[:3] == text.splitlines()[:3]
    assert "docs/api.md" in (REPO / "README.md").read_text(encoding="utf-8")


# -- plots -------------------------------------------------------------------------------------------
def _plot_axes(constraints, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drake_dcg.resources import default_scene_path
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.viz import draw_run

    fig, ax = plt.subplots(figsize=(6.4, 6.4))
    draw_run(ax, load_scene(default_scene_path()), constraints, None,
             title='"go to the red box while staying away from the yellow chair and the blue crate, please"')
    return fig, ax


def _set(*explicit):
    from drake_dcg.resources import default_scene_path
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.symbols import with_implicit_constraints

    return with_implicit_constraints(list(explicit), load_scene(default_scene_path()).names)


def test_the_plot_names_grey_only_when_some_is_visible_and_keeps_its_legend_off_the_scene(tmp_path):
    from drake_dcg.symbols import Constraint

    plain = _set(Constraint("proximity", "base", "red_box"))
    fig, ax = _plot_axes(plain, tmp_path)
    assert "grey" not in ax.get_title() and "goal region green" in ax.get_title()
    legend = ax.get_legend()
    assert legend.get_bbox_to_anchor().transformed(ax.transAxes.inverted()).y1 <= 0.0 + 1e-9  # below the axes
    away = _set(Constraint("proximity", "base", "red_box"),
                Constraint("proximity", "base", "yellow_chair", window="path", expression="inverted"))
    fig, ax = _plot_axes(away, tmp_path)
    assert "where the path may not go grey" in ax.get_title()
    assert all(len(line) <= 72 for line in ax.get_title().splitlines())  # wrapped, not clipped


# -- replays -----------------------------------------------------------------------------------------
def test_the_replay_camera_frames_the_robot_and_the_goal_up_close():
    from drake_dcg.resources import default_scene_path
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.symbols import Constraint
    from drake_dcg.viz import REPLAY_FOV_DEG, goal_points, replay_camera, top_down_camera
    from drake_dcg.world import WorldModel

    world = WorldModel.from_scene(load_scene(default_scene_path()))
    cs = _set(Constraint("proximity", "base", "red_box"), Constraint("proximity", "base", "blue_crate"))
    camera, target = replay_camera(world, cs)
    view = target - camera
    half_fov = np.radians(REPLAY_FOV_DEG) / 2
    for p in goal_points(world, cs):  # the robot's start and every goal cell in view
        to = np.array([p[0], p[1], 0.0]) - camera
        assert np.arccos(np.dot(to, view) / np.linalg.norm(to) / np.linalg.norm(view)) <= half_fov
    assert np.linalg.norm(camera[:2] - np.array(world.robot_pose[:2])) < np.linalg.norm(camera[:2] - target[:2])
    assert camera[2] < top_down_camera(world)[0][2]  # closer than the whole-scene view: a larger robot
    assert 30 < np.degrees(np.arctan2(-view[2], np.linalg.norm(view[:2]))) < 70  # oblique, not top-down


def test_a_replay_meshcat_is_made_without_the_listening_line(caplog):
    import logging

    from drake_dcg.viz import new_meshcat

    with caplog.at_level(logging.INFO, logger="drake"):
        meshcat = new_meshcat()
    assert meshcat.port() > 0
    assert not [r for r in caplog.records if "Meshcat listening" in r.getMessage()]


# -- the diagram API ---------------------------------------------------------------------------------
class _Simulator:
    """Records what advance_until_done asks of a simulator."""

    def __init__(self):
        self.t, self.initialised = 0.0, 0

    def get_mutable_context(self):
        return self

    def get_time(self):
        return self.t

    def Initialize(self):
        self.initialised += 1

    def AdvanceTo(self, t):
        self.t = t


class _Planner:
    def GetMyContextFromRoot(self, context):
        return context

    def motion_done(self, ctx):
        return ctx.t >= 1.0

    def plan_end_time(self, ctx):
        return 1.0

    def status(self, ctx):
        from drake_dcg.systems import PlannerStatus

        return PlannerStatus("done" if ctx.t >= 1.0 else "tracking", 1, 1, "")


def test_advance_until_done_continues_the_simulation_without_initialising_it_again():
    from drake_dcg.systems import advance_until_done

    sim = _Simulator()
    advance_until_done(sim, _Planner(), settle_s=0.2, cap_s=5.0)
    t_first = sim.t
    assert 1.2 <= t_first < 1.5
    advance_until_done(sim, _Planner(), settle_s=0.2, cap_s=5.0)  # a second call goes on from there
    assert sim.initialised == 0 and sim.t == pytest.approx(t_first)


def test_the_status_says_what_is_tracked_not_ok():
    from drake_dcg.planning.planner import PlanResult
    from drake_dcg.systems import _tracking_message

    message = _tracking_message(PlanResult(True, "ok", duration_s=4.25), 0.5, 1)
    assert message == "tracking a 4.25 s plan made at t=0.50 s" and "ok" not in message.split()


def test_a_drive_the_set_did_not_ask_for_is_explained(capsys):
    assert main(["run", "face the yellow chair", "--no-sim"]) == 0
    out = capsys.readouterr().out
    travelled = float(re.search(r"base travelled ([\d.]+) m", out).group(1))
    if travelled >= 0.3:
        assert "note: the base drove" in out and "does not say where it ends" in out
    else:
        assert "note: the base drove" not in out


def test_the_drive_note_is_given_only_for_a_set_without_a_base_goal():
    from types import SimpleNamespace

    from drake_dcg.cli.run import _why_the_base_moved
    from drake_dcg.symbols import Constraint

    facing = _set(Constraint("orientation", "base", "yellow_chair"))
    near = _set(Constraint("proximity", "base", "red_box"))
    drove = SimpleNamespace(path_length_m=1.6)
    note = _why_the_base_moved(SimpleNamespace(recording=drove, constraints=facing))
    assert note.startswith("note: the base drove 1.60 m") and "base facing yellow_chair" in note
    assert _why_the_base_moved(SimpleNamespace(recording=drove, constraints=near)) is None
    assert _why_the_base_moved(SimpleNamespace(recording=SimpleNamespace(path_length_m=0.1), constraints=facing)) is None
