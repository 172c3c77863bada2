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
SINGLE = [{"relation": "proximity", "parent": "base", "child": "red_box"}]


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
    assert (tmp_path / "p.png").stat().st_size > 0 and "planned, not simulated:" in text
    assert "executed" not in text  # --no-sim executes nothing (issue 23, second hunt 14)


def _grounded_alternatives(args):
    """`cli.language.ground` as it is once the language side grounds "go near the red box or the
    yellow chair": two alternative sets (the model is not involved)."""
    from drake_dcg.inference.result import Grounding
    from drake_dcg.world import WorldModel

    scene = load_scene(default_scene_path())
    alts = tuple(tuple((c, 1.0) for c in with_implicit_constraints([C("proximity", "base", name)], scene.names))
                 for name in ("red_box", "yellow_chair"))
    return scene, WorldModel.from_scene(scene), Grounding(args.instruction, alts[0], (), None, 0.0, 0.0,
                                                          alternatives=alts)


@pytest.mark.slow
def test_run_executes_the_shortest_alternative_and_says_so(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("drake_dcg.cli.run.ground", _grounded_alternatives)
    out = tmp_path / "run.json"
    rc = main(["run", "go near the red box or the yellow chair", "--no-sim", "--json", str(out),
               "--plot", str(tmp_path / "p.png")])
    text = capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert rc == 0, text
    plans = doc["alternative_plans"]
    assert [p["planned"] for p in plans] == [True, True] and len(doc["alternatives"]) == 2
    best = min(plans, key=lambda p: p["duration_s"])["index"]
    assert doc["chosen"] == best and doc["constraints"] == doc["alternatives"][best]
    assert "<- chosen (shortest)" in text and "alternative 1: planned" in text
    assert "executed" not in text  # --no-sim (issue 23, second hunt 14)
    assert (tmp_path / "p.png").stat().st_size > 0


def test_a_single_goal_record_has_no_schema2_keys(tmp_path, capsys):
    rc, doc, _ = _run(tmp_path, capsys, SINGLE)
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
