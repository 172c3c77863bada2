"""Issue 23: a relation added as one module (tests/relations/in_line.py) is parsed, described,
planned, judged, checked for conflicts and drawn by the product without any other change."""
from __future__ import annotations

import json
import re
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from drake_dcg.cli import main
from drake_dcg.planning import conflicts
from drake_dcg.place_regions import point_margins
from drake_dcg.regions import base_region_mask
from drake_dcg.relations import ENV, RelationSpec, RelationSpecError, register, registry, unregister
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import ConstraintFormatError, constraints_from_json, with_implicit_constraints
from drake_dcg.viz import has_base_goal
from drake_dcg.world import WorldModel

PLUGIN = Path(__file__).parent / "relations" / "in_line.py"
# The table's centre line is y = 1.5 (it is not turned): the band 1.25 <= y <= 1.75.
SCENE = dict(robot="mobile_manipulator", robot_pose=[0.0, 0.0, 0.0], workspace=[-4, 4, -4, 4], objects=[
    dict(name="table", type="box", color="red", size=[0.4, 0.4, 0.4], pose=[2.0, 1.5, 0.0]),
    dict(name="chair", type="chair", color="blue", pose=[-1.5, -1.0, 0.0])])


@pytest.fixture
def in_line(monkeypatch):
    """The example relation, loaded as a user would: from DRAKE_DCG_RELATIONS, on first use."""
    monkeypatch.setenv(ENV, str(PLUGIN))
    monkeypatch.setattr(registry, "_LOADED", False)
    spec = registry.get("in_line")
    if spec is None:  # imported by an earlier test, then unregistered
        spec = register(sys.modules["drake_dcg_relation_in_line"].SPEC)
    yield spec
    unregister("in_line")


def world():
    return WorldModel.from_scene(parse_scene(SCENE))


def test_a_constraints_file_names_the_relation_after_its_module_is_loaded(in_line):
    [c] = constraints_from_json([{"relation": "in_line", "parent": "base", "child": "table"}])
    assert c == C("in_line", "base", "table") and c.describe() == "base in line with table at the end"
    assert C("in_line", "base", "table", "path", "inverted", stage=2).describe() == \
        "base off table's centre line all along the path of stage 2"


@pytest.mark.parametrize("bad, words", [
    (dict(relation="in_line", parent="gripper", child="table"), ["[0]", "in_line", "parent base"]),
    (dict(relation="in_line", parent="base", child="table", window="once", expression="inverted"), ["once", "active"]),
    (dict(relation="in_line", parent="base", child="table", distance=1.0), ["only proximity takes a distance"]),
    (dict(relation="in_line", parent="base", child="table", child2="chair"), ["only relation 'between'"]),
])
def test_bad_fields_of_the_new_relation_are_refused_naming_the_entry(in_line, bad, words):
    with pytest.raises(ConstraintFormatError) as e:
        constraints_from_json([bad])
    for w in words:
        assert w in str(e.value)


def test_without_its_module_the_relation_is_unknown(monkeypatch):
    monkeypatch.delenv(ENV, raising=False)
    monkeypatch.setattr(registry, "_LOADED", False)
    with pytest.raises(ConstraintFormatError, match="unknown relation 'in_line'.*DRAKE_DCG_RELATIONS"):
        C("in_line", "base", "table")


def test_a_missing_relation_module_is_refused_naming_the_variable(monkeypatch, tmp_path):
    monkeypatch.setenv(ENV, str(tmp_path / "nowhere.py"))
    monkeypatch.setattr(registry, "_LOADED", False)
    with pytest.raises(ConstraintFormatError, match=f"{ENV} entry .*nowhere.py.*no such file"):
        constraints_from_json([{"relation": "in_line", "parent": "base", "child": "table"}])


def test_a_spec_that_cannot_be_honoured_is_refused(in_line):
    with pytest.raises(RelationSpecError, match="windows"):
        register(replace(in_line, name="in_line_sometimes", windows=("sometimes",)))
    with pytest.raises(RelationSpecError, match="built in"):
        register(replace(in_line, name="between"))
    with pytest.raises(RelationSpecError, match="parents"):
        register(replace(in_line, name="grip_line", parents=("gripper",)))
    with pytest.raises(RelationSpecError, match="registered already"):
        register(replace(in_line, strict=True))
    assert register(in_line) is in_line  # the same spec twice: a no-op


def test_its_geometry_is_the_goal_region_of_the_plots_and_the_conflict_grid(in_line):
    w = world()
    c = C("in_line", "base", "table")
    P = np.array([[0.0, 1.5], [3.5, 1.7], [1.0, 1.8], [1.0, 1.0]])
    assert (point_margins(w, c, P) >= 0).tolist() == [True, True, False, False]
    assert (point_margins(w, c.inverted(), P) > 0).tolist() == [False, False, True, True]
    ys = np.array([1.0, 1.3, 1.5, 1.7, 2.0])
    assert base_region_mask(w, [c], "terminal", np.array([0.0]), ys)[:, 0].tolist() == [False, True, True, True, False]
    assert has_base_goal([c]) and not has_base_goal([C("orientation", "base", "table")])


def test_conflicts_the_grid_finds_and_a_spec_reports(in_line):
    w = world()
    near_chair = C("proximity", "base", "chair")
    found = conflicts.find_plan_conflicts(w, with_implicit_constraints([C("in_line", "base", "table"), near_chair],
                                                                       w.names))
    assert len(found) == 1 and "no base position" in found[0].reason
    assert not conflicts.find_plan_conflicts(w, with_implicit_constraints([C("in_line", "base", "table")], w.names))
    start_on_line = dict(SCENE, robot_pose=[0.0, 1.5, 0.0])
    w2 = WorldModel.from_scene(parse_scene(start_on_line))
    found = conflicts.find_plan_conflicts(w2, [C("in_line", "base", "table", "path", "inverted")])
    assert found and "already broken at the start" in found[0].reason
    walled = register(replace(in_line, name="in_line_walled", conflicts=lambda world, c: f"{c.child} is walled off"))
    try:
        found = conflicts.find_plan_conflicts(w, [C("in_line_walled", "base", "table")])
        assert [f.reason for f in found] == ["table is walled off"]
    finally:
        unregister(walled.name)


def test_the_planning_plant_keeps_objects_along_the_region_far_from_its_object(in_line):
    from drake_dcg.planning.relevance import ROBOT_REACH_M, relevant_objects

    scene = dict(SCENE, robot_pose=[0.0, -3.0, 0.0], objects=SCENE["objects"] + [
        dict(name="crate", type="box", color="green", size=[0.4, 0.4, 0.4], pose=[-3.5, 1.6, 0.0])])
    w = WorldModel.from_scene(parse_scene(scene))
    keep = relevant_objects(w, [C("in_line", "base", "table")], robot_radius=ROBOT_REACH_M)
    assert "crate" in keep  # on the table's centre line, 5.5 m from the table
    assert "crate" not in relevant_objects(w, [C("proximity", "base", "table")], robot_radius=ROBOT_REACH_M)


@pytest.mark.slow
def test_run_constraints_plans_simulates_judges_and_draws_the_new_relation(in_line, tmp_path):
    from drake_dcg.execution import judge, run_constraints

    scene_file, cs_file = tmp_path / "scene.json", tmp_path / "c.json"
    scene_file.write_text(json.dumps(SCENE))
    cs_file.write_text(json.dumps([{"relation": "in_line", "parent": "base", "child": "table"},
                                   {"relation": "proximity", "parent": "base", "child": "table"}]))
    out, plot = tmp_path / "run.json", tmp_path / "run.png"
    assert main(["run", "--scene", str(scene_file), "--constraints", str(cs_file), "--json", str(out),
                 "--plot", str(plot), "-q"]) == 0
    record = json.loads(out.read_text())
    assert record["satisfied"] is True and plot.stat().st_size > 10_000
    assert any(c["relation"] == "in_line" for c in record["constraints"])
    # The judge measures with the relation's geometry: the motion that ends on the line fails its inversion.
    scene = parse_scene(SCENE)
    outcome = run_constraints(scene, with_implicit_constraints([C("in_line", "base", "table"),
                                                                C("proximity", "base", "table")], scene.names))
    assert outcome.exit_code == 0 and outcome.judgement.satisfied
    x, y = outcome.recording.base[-1][:2]
    assert abs(y - 1.5) <= 0.25
    verdict = judge(outcome.recording, [C("in_line", "base", "table").inverted()], scene)
    assert not verdict.satisfied and verdict.verdicts[0].margin < 0
    # once (SPEC 9.3): on the way to the chair the base crosses the table's line, then leaves it.
    outcome = run_constraints(scene, with_implicit_constraints([C("in_line", "base", "table", "once"),
                                                                C("proximity", "base", "chair")], scene.names))
    assert outcome.exit_code == 0 and outcome.judgement.satisfied
    ys = np.asarray(outcome.recording.base)[:, 1]
    assert (np.abs(ys - 1.5) <= 0.25).any() and abs(ys[-1] - 1.5) > 0.25


def test_a_dcg_relation_is_a_variable_of_the_default_symbol_space_only(in_line):
    from drake_dcg.inference.space import SpaceConfig

    assert ("in_line", ("base",)) in SpaceConfig().relation_parents
    assert "in_line" not in dict(SpaceConfig.paper().relation_parents)
    quiet = register(replace(in_line, name="in_line_quiet", dcg=False))
    try:
        assert "in_line_quiet" not in dict(SpaceConfig().relation_parents)
    finally:
        unregister(quiet.name)
    unregister("in_line")
    assert "in_line" not in dict(SpaceConfig().relation_parents)


@pytest.mark.slow
def test_train_learns_the_words_of_the_new_relation_and_run_executes_them(in_line, tmp_path, monkeypatch, capsys):
    """Twelve plain cases ("go in line with X" / "go to X", tests/data/relations/) and the relation's
    preposition (in_line_words.yaml): the model grounds the words to in_line in a scene it never saw."""
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(PLUGIN.parent / "in_line_words.yaml"))
    data = Path(__file__).parent / "data" / "relations" / "in_line_cases.jsonl"
    model = tmp_path / "model"
    assert main(["train", str(data), "--out", str(model)]) == 0
    monkeypatch.delenv("DRAKE_DCG_LEXICON")  # the model carries its words
    scene_file = tmp_path / "scene.json"
    scene_file.write_text(json.dumps(SCENE))
    for text, relation in (("go in line with the blue chair", "in_line"), ("go to the red box", "proximity")):
        out = tmp_path / "g.json"
        assert main(["ground", "--model", str(model), "--scene", str(scene_file), text, "--json", str(out), "-q"]) == 0
        chosen = [c for c in json.loads(out.read_text())["constraints"] if c["relation"] != "contact"]
        assert [(c["relation"], c["child"]) for c in chosen] == [(relation, "chair" if "chair" in text else "table")]
    out = tmp_path / "run.json"
    assert main(["run", "--model", str(model), "--scene", str(scene_file), "go in line with the red box",
                 "--json", str(out), "-q"]) == 0
    record = json.loads(out.read_text())
    assert record["satisfied"] is True and abs(record["trajectory"]["base"][-1][1] - 1.5) <= 0.25
    # Without the relation's module the model is refused, saying where relations come from.
    monkeypatch.delenv(ENV)
    monkeypatch.setattr(registry, "_LOADED", False)
    unregister("in_line")
    capsys.readouterr()
    assert main(["ground", "--model", str(model), "--scene", str(scene_file), "go to the red box", "-q"]) == 2
    err = capsys.readouterr().err
    assert "unknown relation 'in_line'" in err and ENV in err


def test_the_extending_page_walks_through_this_example_with_files_that_exist():
    repo = Path(__file__).parent.parent
    text = (repo / "docs" / "extending.md").read_text(encoding="utf-8")
    section = text[text.index("## A new relation"):]
    paths = set(re.findall(r"`?((?:tests|drake_dcg)/[\w/]+\.(?:py|yaml|jsonl))`?", section))
    assert {"tests/relations/in_line.py", "tests/relations/in_line_words.yaml",
            "tests/data/relations/in_line_cases.jsonl", "tests/test_relation_registry.py"} <= paths
    for p in paths:
        assert (repo / p).is_file(), p
    assert "DRAKE_DCG_RELATIONS" in section and "RelationSpec" in section
