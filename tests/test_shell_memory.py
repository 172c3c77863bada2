"""SPEC 9.7: the shell asks, reads the answer and remembers the conversation (a scripted
conversation through the real shell's standard input)."""
from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

from drake_dcg.cli import main
from drake_dcg.inference import load_model
from drake_dcg.inference.dialogue import Dialogue
from drake_dcg.resources import default_model_dir, scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.world import WorldModel

CONVERSATION = [
    "go to the cone",           # 1 a question: two cones
    "2",                        # 2 the answer: the one on the right
    "face it",                  # 3 "it" across turns: that cone
    "go to the other one",      # 4 the other cone
    "again",                    # 5 the same instruction again
    "go back",                  # 6 where the last motion started
    "go to the cone",           # 7 asked again
    "never mind",               # 8 the question dropped
    "go to the barl",           # 9 a spelling question: ball or barrel
    "the barrel",               # 10 its answer
    "touch it",                 # 11 "it": the barrel
]


def test_a_scripted_conversation_through_the_shell(monkeypatch, capsys):
    monkeypatch.setattr("sys.stdin", io.StringIO("\n".join(CONVERSATION) + "\n:quit\n"))
    assert main(["shell", "--scene", "yard"]) == 0
    captured = capsys.readouterr()
    out, err = captured.out, captured.err
    assert "Traceback" not in out + err
    lines = out.splitlines()
    questions = [l for l in lines if l.startswith("question: ")]
    assert len(questions) == 3
    assert questions[0] == questions[1] == ("question: Which cone do you mean: 1 the orange cone on your left "
                                            "(-0.5, 0.8), 2 the orange cone on your right (-0.5, -0.8)?")
    assert questions[2] == "question: By 'barl', do you mean 1 'ball' or 2 'barrel'?"
    goals = [l.strip() for l in lines if l.startswith("   1.00  base within") or l.startswith("   1.00  base facing")
             or l.startswith("   1.00  gripper touching")]
    assert goals == ["1.00  base within 0.8 m of orange_cone_2 at the end",         # 2
                     "1.00  base facing orange_cone_2 (within 15 deg) at the end",  # 3
                     "1.00  base within 0.8 m of orange_cone at the end",           # 4
                     "1.00  base within 0.8 m of orange_cone at the end",           # 5
                     "1.00  base within 0.8 m of where the robot started at the end",  # 6
                     "1.00  base within 0.8 m of blue_barrel at the end",           # 10
                     "1.00  gripper touching blue_barrel (within 0.02 m) at the end"]               # 11
    assert "read 'it' as orange_cone_2 (the last turn's)" in out
    assert "read 'the other one' as orange_cone" in out
    assert "going back to (-3.00, 0.00), where the last motion started" in out
    assert 'dropped the question about "go to the cone"' in out


def test_the_dialogue_api_remembers_and_an_unrelated_line_drops_a_question():
    model = load_model(default_model_dir())
    w = WorldModel.from_scene(load_scene(scene_path("yard")))
    d = Dialogue(model)
    assert d.turn("go to the cone", w).kind == "question"
    t = d.turn("go to the barrel", w)  # not an answer: an instruction of its own
    assert t.kind == "grounding" and {c.child for c in t.grounding.explicit} == {"blue_barrel"}
    assert d.pending is None and "dropped" in t.message
    assert d.turn("again", w).grounding.constraint_set == t.grounding.constraint_set
    with pytest.raises(ValueError, match="picks none of the options"):
        d.turn("go to the cone", w)
        d.turn("the blue one", w)
    assert d.pending is not None  # a wrong answer leaves the question waiting


@pytest.mark.slow
def test_the_shell_as_a_subprocess_executes_and_carries_the_pose(tmp_path):
    script = "go to the cone\nthe one on your left\ngo back\n:scene\n:quit\n"
    env = dict(os.environ)
    r = subprocess.run([sys.executable, "-m", "drake_dcg", "shell", "--scene", "yard", "--execute"], input=script,
                       capture_output=True, text=True, timeout=600, env=env, cwd=Path(__file__).resolve().parents[1])
    assert r.returncode == 0, r.stderr
    assert "question: Which cone do you mean" in r.stdout
    assert r.stdout.count("executed:") == 2 and "every constraint satisfied: yes" in r.stdout
    x = float(r.stdout.split("robot at (")[1].split(",")[0])
    assert abs(x - (-3.0)) < 0.8  # back near where the first motion started


PICK_AND_PLACE = [
    "pick up a block",                   # 1 two blocks: asked
    "the yellow one",                    # 2 answered
    "put it on the table",               # 3 "it": the yellow block; two tables: asked
    "the white one",                     # 4 answered: pick it up, put it on the white table
    "put the other block on the table",  # 5 "the other block": the blue one; the table asked again
    "the one with the cup on it",        # 6 the orange table
]


def test_a_pick_and_place_conversation_through_the_shell(monkeypatch, capsys):
    scene = Path(__file__).parent / "data" / "cases" / "scenes" / "q_two_tables.yaml"
    monkeypatch.setattr("sys.stdin", io.StringIO("\n".join(PICK_AND_PLACE) + "\n:quit\n"))
    assert main(["shell", "--scene", str(scene)]) == 0
    out = capsys.readouterr().out
    questions = [line for line in out.splitlines() if line.startswith("question: ")]
    assert questions == [
        "question: Which block do you mean: 1 the blue block on the white table (-2.0, 1.2), "
        "2 the yellow block on your left (1.0, 2.0)?",
        "question: (read 'it' as yellow_block (the last turn's)) Which table do you mean: 1 the orange table with "
        "the cup on it (2.0, 0.0), 2 the white table with the blue block on it (-2.0, 1.0)?",
        "question: (read 'the other block' as blue_block (the one the last turn did not name)) Which table do you "
        "mean: 1 the orange table with the cup on it (2.0, 0.0), 2 the white table on your left (-2.0, 1.0)?"]
    goals = [line.strip() for line in out.splitlines() if line.startswith("   1.00  ") and "contact" not in line
             and "touch" not in line]
    assert "1.00  gripper holding yellow_block at the end" in goals
    assert "1.00  yellow_block resting on white_table at the end of stage 2" in goals
    assert "1.00  blue_block resting on orange_table at the end of stage 2" in goals


def test_the_shell_asks_where_a_place_attaches_and_reads_the_answer(monkeypatch, capsys):
    """SPEC 9.7's attachment question in the shell: "next to it" answers the verb's reading."""
    scene = Path(__file__).parent / "data" / "cases" / "scenes" / "m_kitchen.yaml"
    script = ["grab the blue block and put it on the counter next to the tin", "next to it",
              "put it on the counter next to the tin", "anywhere on the counter"]
    monkeypatch.setattr("sys.stdin", io.StringIO("\n".join(script) + "\n:quit\n"))
    assert main(["shell", "--scene", str(scene)]) == 0
    out = capsys.readouterr().out
    questions = [line for line in out.splitlines() if line.startswith("question: ")]
    assert len(questions) == 2 and all("By 'on the counter next to the tin', do you mean 1 next to the tin" in q
                                       for q in questions)
    goals = [line.strip() for line in out.splitlines() if line.startswith("   1.00  ") and "blue_block" in line
             and "contact" not in line]
    assert "1.00  blue_block within 0.15 m of green_can, resting at the end of stage 2" in goals
    assert "1.00  blue_block resting on white_counter at the end of stage 2" in goals
