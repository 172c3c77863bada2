"""Issue 22's target: a phrase answer picks the option a person means in at least 95 % of the
question cases (benchmarks/answer_phrases.py over every case file of the checkout)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _bench():
    spec = importlib.util.spec_from_file_location("answer_phrases", ROOT / "benchmarks" / "answer_phrases.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


KNOWN_NOT_ASKED = {
    "gamer-71", "british-70",  # "put X on S next to Y": SPEC 9.7's attachment question; refused naming both
    "parent-73",               # "the far cone": refused, naming "the farthest cone"
    "british-09", "british-77",  # "park up on the left hand side of", "on the table right by": not parsed
}


def test_phrase_answers_pick_the_meant_option_in_95_percent_of_the_question_cases():
    bench = _bench()
    files = [f for f in bench.DEFAULT_FILES if f.startswith(str(ROOT))]  # the repository's own files
    report = bench.measure(files)
    # every question case is asked, with exactly its readings as options, but the round-3 session-2
    # blind lines whose question the product does not ask yet (refused naming the readings, or not
    # parsed; docs/results.md lists them as open)
    not_asked = {r["id"] for r in report["not_asked"]}
    assert report["cases"] >= 40 and not_asked <= KNOWN_NOT_ASKED, not_asked - KNOWN_NOT_ASKED
    assert report["exact"] == report["cases"] - len(not_asked)
    kinds = report["by_kind"]
    assert {"colour", "place", "from the robot", "frame", "position", "by hand"} <= set(kinds)
    assert report["phrase_answers"] >= 1000
    assert report["phrase_rate"] >= 0.95, [r for r in report["rows"] if not r["ok"]][:10]


def test_the_answers_are_generated_from_what_sets_the_options_apart():
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.world import WorldModel
    from drake_dcg.lexicon import load_lexicon

    bench = _bench()
    w = WorldModel.from_scene(load_scene(ROOT / "tests" / "data" / "cases" / "scenes" / "q_two_tables.yaml"))
    said = bench.object_answers(w, load_lexicon(), [w.object("red_cup"), w.object("green_can")])
    cup = {a for a, _ in said["red_cup"]}
    assert {"the red one", "the cup", "the one on the orange table"} <= cup  # two tables: its colour
    assert not {a for a, _ in said["green_can"]} & cup  # nothing said of both
