"""People-written instructions typed blind (by testers who saw only `drake-dcg scene`
and a paragraph on what the robot can do), scored once as they came, then kept here:
the product must stay right by SPEC on them and never answer wrongly with exit 0."""
from __future__ import annotations

import importlib.util
import json
import os
import tempfile
from collections import Counter
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BLIND = ROOT / "tests" / "data" / "cases" / "blind"


def _scorer():
    spec = importlib.util.spec_from_file_location("score_blind", ROOT / "benchmarks" / "score_blind.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# Share right by SPEC each set must keep, a little under what the product reaches now (first
# sight: blind1 61 % at the start of round 2; blind2 87.1 %, blind3 96.7 %, blind4 93.8 %,
# blind5 96.9 %, blind6 93.3 %; now 98.8-100 %; round 3's first sight: blind7 (a child) 92 %,
# blind8 (voice dictation) 94 %, blind9 (a texting teenager) 96 %; docs/results.md): a floor, so
# nothing regresses.
FLOORS = {"blind1.jsonl": 0.97, "blind2.jsonl": 0.97, "blind3.jsonl": 0.97, "blind4.jsonl": 0.96,
          "blind5.jsonl": 0.96, "blind6.jsonl": 0.96, "blind7.jsonl": 0.90, "blind8.jsonl": 0.92,
          "blind9.jsonl": 0.94,
          # round 3, session 2 (docs/results.md): first sight blind10 gamer 68.8 %, blind11 Spanish L1
          # 92.5 %, blind12 parent 86.2 % (at the session's start), blind13 lab protocol 98.8 %,
          # blind14 British colloquial 87.5 %, blind15 German L1 86.2 % (the merged product)
          "blind10.jsonl": 0.93, "blind11.jsonl": 0.90, "blind12.jsonl": 0.94, "blind13.jsonl": 0.96,
          "blind14.jsonl": 0.86, "blind15.jsonl": 0.85,
          # round 3, sessions 3 and 4 (docs/results.md), each a little under the merged product of
          # session 5 (right by SPEC, a lexicon extension that gives what the tester meant counted
          # right): s3_* six personas of session 3, s4_* three of session 4
          # (now 100 / 96.2 / 100 / 98.8 / 100 / 96.2 %; 96.2 / 98.8 / 85.0 %)
          "s3_aussie.jsonl": 0.97, "s3_dev.jsonl": 0.94, "s3_french.jsonl": 0.97, "s3_indian.jsonl": 0.96,
          "s3_mandarin.jsonl": 0.97, "s3_nurse.jsonl": 0.94,
          "s4_chef.jsonl": 0.94, "s4_russian.jsonl": 0.96, "s4_southern.jsonl": 0.83}

# Lines whose SPEC label and the tester's intent disagree where the product gives the intent with
# exit 0 and SPEC's words do not clearly give it, so the label stays: the floor does not count them
# as wrong, but each must still give exactly the intent (`meant`), and nothing else may.
SPEC_DISAGREEMENTS = {
    # "yellow block -> shelf, avoid chair": the product reads the arrow as "move ... to" (pick up,
    # put on the shelf), as the nurse meant; SPEC 9.4 / 8.2 define no arrow (a bare object phrase
    # is "go to" it), so SPEC's label (go to both) stands until SPEC says what an arrow means
    "nurse-72",
}
# Lines whose tester also wanted a facing that no word of the instruction asks for (SPEC 5: only
# "face" / "turn to" ... give an orientation): the product's exit 0 gives the words' reading, which
# is the tester's intent without that facing. `meant` keeps the facing (it is what they meant, and
# score_blind counts these wrong as meant); here each must give exactly the intent minus it.
UNSAID_FACING = {"aussie-21", "french-13", "french-52"}


def _without_facing(case: dict) -> dict:
    meant = dict(case["meant"])
    meant["constraints"] = [c for c in meant["constraints"] if c["relation"] != "orientation"]
    return {**case, "meant": meant}


@pytest.mark.parametrize("name", sorted(FLOORS))
def test_blind_probes_are_answered_right_and_never_wrongly(name):
    score = _scorer()
    cases = [json.loads(line) for line in (BLIND / name).read_text(encoding="utf-8").splitlines() if line.strip()]
    counts, wrong = Counter(), []
    with tempfile.TemporaryDirectory() as wd:
        for case in cases:
            # DRAKE_DCG_TEST_MODEL: a model a branch trained (default: the shipped one)
            rc, data, msg, tb = score.ground(case["instruction"], case["scene"], wd, os.environ.get("DRAKE_DCG_TEST_MODEL"))
            cls, _ = score.classify(case, rc, data, msg, tb)
            if case["id"] in SPEC_DISAGREEMENTS and cls == "WRONG (exit 0)":
                cls = "meant" if score.classify(score.as_meant(case), rc, data, msg, tb)[0] == "correct" else cls
            if case["id"] in UNSAID_FACING and cls == "WRONG (exit 0)":
                said = score.as_meant(_without_facing(case))
                cls = "unsaid facing" if score.classify(said, rc, data, msg, tb)[0] == "correct" else cls
            counts[cls] += 1
            if cls in ("WRONG (exit 0)", "crash"):
                wrong.append((case["id"], case["instruction"], cls))
    # "lenient": SPEC's words refused it, the product now reads it as the tester wrote it meant (SPEC
    # 9.4: the team adds the forms fresh probes show; SPEC 3 allows a lexicon extension): right too
    right = counts["correct"] + counts["correct (variant)"] + counts["correct refusal"] + counts["lenient"]
    assert not wrong, wrong  # the worst defect: an exit 0 that means something else
    assert right / len(cases) >= FLOORS[name], dict(counts)


def test_every_blind_set_has_a_floor():
    sets = [p for pattern in ("blind*.jsonl", "s3_*.jsonl", "s4_*.jsonl") for p in BLIND.glob(pattern)]
    assert {p.name for p in sets if "as_typed" not in p.name} == set(FLOORS)


def test_the_spec_disagreements_are_lines_of_the_sets():
    ids = {json.loads(line)["id"] for p in BLIND.glob("s3_*.jsonl") for line in p.read_text(encoding="utf-8").splitlines()
           if line.strip()}
    assert SPEC_DISAGREEMENTS <= ids and UNSAID_FACING <= ids


def test_the_scorer_judges_questions_by_their_options_and_can_score_against_the_intent():
    score = _scorer()
    near = lambda o: {"relation": "proximity", "parent": "base", "child": o, "window": "terminal", "expression": "active"}
    case = {"question": {"options": [[near("a")], [near("b")]]}, "meant": {"constraints": [near("a")]}}
    asked = {"question": {"options": [{"constraints": [near("b")]}, {"constraints": [near("a")]}]}}
    assert score.classify(case, 2, asked, "which one?", None)[0] == "correct"
    assert score.classify(case, 2, {"refused": {"kind": "x"}}, "no", None)[0] == "refused (has meaning)"
    assert score.classify(case, 0, {"constraints": [near("a")]}, "", None)[0] == "WRONG (exit 0)"
    meant = score.as_meant(case)
    assert score.classify(meant, 0, {"constraints": [near("a")]}, "", None)[0] == "correct"
    assert score.classify(meant, 2, asked, "which one?", None)[0] == "refused (has meaning)"


def test_the_scorer_reads_between_in_either_order():
    score = _scorer()
    a = {"relation": "between", "parent": "base", "child": "x", "child2": "y", "window": "terminal", "expression": "active"}
    assert score.canon_set([a]) == score.canon_set([dict(a, child="y", child2="x")])


def test_an_extension_that_gives_what_the_tester_meant_is_lenient_not_wrong():
    score = _scorer()
    near = lambda o: {"relation": "proximity", "parent": "base", "child": o, "window": "terminal", "expression": "active"}
    case = {"expect_exit": 2, "message_all": ["until"], "meant": {"constraints": [near("door")]}}
    assert score.classify(case, 0, {"constraints": [near("door")]}, "", None)[0] == "lenient"
    assert score.classify(case, 0, {"constraints": [near("sink")]}, "", None)[0] == "WRONG (exit 0)"


def test_the_scorer_leaves_out_the_on_that_a_placement_beside_an_object_implies():
    # SPEC 9.8: "put the cup on the floor next to the box" with the box on the floor is the same
    # set with or without on(cup, floor); with the box on a table, on(cup, floor) says something
    score = _scorer()
    near = {"relation": "proximity", "parent": "cup", "child": "box", "window": "terminal", "expression": "active"}
    on_floor = {"relation": "on", "parent": "cup", "child": "floor", "window": "terminal", "expression": "active"}
    on_floor_scene = {"objects": [{"name": "box"}, {"name": "cup"}]}
    on_table_scene = {"objects": [{"name": "box", "rests_on": "table"}, {"name": "cup"}, {"name": "table"}]}
    same = score.supports_of(on_floor_scene)
    assert score.canon_set(score.without_implied_on([near, on_floor], same)) == score.canon_set([near])
    other = score.supports_of(on_table_scene)
    assert score.canon_set(score.without_implied_on([near, on_floor], other)) != score.canon_set([near])
