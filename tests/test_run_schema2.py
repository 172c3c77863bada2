"""`drake-dcg run` with staged sets and alternatives (SPEC 8.2, 8.3): `trajectory.stage_ends`,
`chosen`, every alternative's outcome, the plot and the replay's stage regions."""
from __future__ import annotations

import json

import pytest

from drake_dcg.cli import main
from drake_dcg.execution import run_constraints
from drake_dcg.resources import default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import with_implicit_constraints

STAGED = [{"relation": "proximity", "parent": "base", "child": "red_box", "stage": 1},
          {"relation": "proximity", "parent": "base", "child": "green_box", "stage": 2}]
ALTERNATIVES = [[{"relation": "proximity", "parent": "base", "child": "red_box"}],
                [{"relation": "proximity", "parent": "base", "child": "yellow_chair"}]]


def _run(tmp_path, capsys, data, *extra):
    f = tmp_path / "set.json"
    f.write_text(json.dumps(data))
    out = tmp_path / "run.json"
    rc = main(["run", "--constraints", str(f), "--no-sim", "--json", str(out), *extra])
    text = capsys.readouterr().out
    return rc, json.loads(out.read_text()), text


@pytest.mark.slow
def test_run_writes_stage_ends_and_numbers_the_plot(tmp_path, capsys):
    rc, doc, text = _run(tmp_path, capsys, STAGED, "--plot", str(tmp_path / "p.png"))
    assert rc == 0, text
    ends = doc["trajectory"]["stage_ends"]
    assert len(ends) == 2 and ends[0] < ends[1] == doc["trajectory"]["t"][-1]
    assert [c.get("stage") for c in doc["constraints"][:2]] == [1, 2]
    assert (tmp_path / "p.png").stat().st_size > 0 and "executed:" in text


@pytest.mark.slow
def test_run_executes_the_shortest_alternative_and_says_so(tmp_path, capsys):
    rc, doc, text = _run(tmp_path, capsys, ALTERNATIVES)
    assert rc == 0, text
    plans = doc["alternative_plans"]
    assert [p["planned"] for p in plans] == [True, True] and len(doc["alternatives"]) == 2
    best = min(plans, key=lambda p: p["duration_s"])["index"]
    assert doc["chosen"] == best and doc["constraints"] == doc["alternatives"][best]
    assert "<- executed (shortest)" in text and "alternative 1: planned" in text


def test_a_single_goal_record_has_no_schema2_keys(tmp_path, capsys):
    rc, doc, _ = _run(tmp_path, capsys, ALTERNATIVES[0])
    assert rc == 0
    assert not {"chosen", "alternative_plans", "alternatives", "replans", "motion_s"} & set(doc)
    assert "stage_ends" not in doc["trajectory"] and "stages" not in doc["plan"]


@pytest.mark.slow
def test_the_replay_draws_a_region_per_stage():
    scene = load_scene(default_scene_path())
    cs = with_implicit_constraints([C("proximity", "base", "red_box", stage=1),
                                    C("proximity", "base", "green_box", stage=2)], scene.names)
    seen = {}
    out = run_constraints(scene, cs, html=lambda meshcat: seen.update(
        {k: meshcat.HasPath(f"/drake_dcg/goal_region/stage_{k}") for k in (1, 2, 3)}))
    assert out.exit_code == 0, out.violations
    assert seen == {1: True, 2: True, 3: False}
