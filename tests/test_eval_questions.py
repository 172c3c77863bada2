"""SPEC 9.7 in `drake-dcg eval`, with and without --run: a case whose answer is a question is right
when the question's options are exactly its sets (nothing is run), a refusal case when it is
refused naming its word; the JSON report holds what was asked and counts the question cases."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from drake_dcg.cli import main

DATA = Path(__file__).parent / "data" / "cases"


@pytest.fixture()
def cases(tmp_path):
    """The round 3 cone question (right), the same with wrong options (wrong), a refusal case."""
    cone = json.loads(next(line for line in (DATA / "round3.jsonl").read_text().splitlines()
                           if '"public3-28"' in line))
    wrong = dict(cone, id="cone-wrong")
    barrel = [dict(c, child="blue_barrel") if c["relation"] == "proximity" else c
              for c in cone["question"]["options"][1]]
    wrong["question"] = {"options": [cone["question"]["options"][0], barrel]}
    refusal = {"id": "push", "scene": "scenes/yard.yaml", "instruction": "push the cone", "exit": 2,
               "refuse": "cannot-do", "mentions": "push"}
    path = tmp_path / "questions.jsonl"
    path.write_text("".join(json.dumps(d) + "\n" for d in (cone, wrong, refusal)))
    (tmp_path / "scenes").symlink_to(DATA / "scenes")
    return path


@pytest.mark.parametrize("run", [False, True])
def test_question_cases_are_judged_by_their_options(cases, tmp_path, run):
    out = tmp_path / f"report_{run}.json"
    assert main(["eval", str(cases), "--json", str(out), "-q", *(["--run"] if run else [])]) == 0
    report = json.loads(out.read_text())
    rows = {r["id"]: r for r in report["cases"]}
    assert [rows[k]["correct"] for k in ("public3-28", "cone-wrong", "push")] == [True, False, True]
    assert report["questions"] == {"expected": 2, "asked_right": 1, "asked": 2}
    asked = rows["public3-28"]["question"]
    assert asked["text"].startswith("Which cone do you mean: 1 the orange cone on your left")
    assert [{c["child"] for c in o["constraints"] if c["relation"] == "proximity"} for o in asked["options"]] == \
        [{"orange_cone"}, {"orange_cone_2"}]
    assert len(rows["cone-wrong"]["expected_question"]) == 2
    if run:  # asked, nothing run: exit 2 as `run` gives, and a right question is a success
        assert [rows[k]["exit_code"] for k in ("public3-28", "cone-wrong", "push")] == [2, 2, 2]
        assert [rows[k]["satisfied"] for k in ("public3-28", "cone-wrong", "push")] == [True, False, True]
        assert rows["cone-wrong"]["failure"].startswith("question: Which cone")
        assert report["accuracy"] == pytest.approx(2 / 3) and report["success_rate"] == pytest.approx(2 / 3)
