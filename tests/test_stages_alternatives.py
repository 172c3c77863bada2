"""Stages and alternatives (SPEC 8.2, 8.3): the structure layer from words alone, and
grounding with the shipped model through drake_dcg.inference.alternatives."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from drake_dcg.cases import CaseFormatError, load_cases
from drake_dcg.cli import main
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.inference.errors import AmbiguousReferenceError, NoReferentError
from drake_dcg.inference.evaluate import evaluate
from drake_dcg.language.parser import parse
from drake_dcg.language.structure import (TooManyAlternativesError, TooManyStagesError, analyse_structure)
from drake_dcg.lexicon import load_lexicon
from drake_dcg.resources import default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import MAX_STAGES, Constraint
from drake_dcg.world import WorldModel

from helpers import world

SCENES = Path(__file__).parent / "data" / "cases" / "scenes"


def structure(text: str) -> list[str]:
    return analyse_structure(parse(text, k=1)[0], load_lexicon(), MAX_STAGES).describe()


# --------------------------------------------------------------------------- words alone


@pytest.mark.parametrize("text, lines", [
    ("go to the red box, then face the yellow chair", ["stage 1: go to the red box", "stage 2: face the yellow chair"]),
    ("go to the red box and then to the blue crate", ["stage 1: go to the red box", "stage 2: go to the blue crate"]),
    ("first touch the blue crate, then go to the yellow chair",
     ["stage 1: touch the blue crate", "stage 2: go to the yellow chair"]),
    ("go to the red box, after that the blue crate, and finally the green box",
     ["stage 1: go to the red box", "stage 2: go to the blue crate", "stage 3: go to the green box"]),
    ("after touching the green box, go to the red box", ["stage 1: touch the green box", "stage 2: go to the red box"]),
    ("before going to the red box, face the chair", ["stage 1: face the chair", "stage 2: go to the red box"]),
    ("before you go to the red box, face the chair", ["stage 1: face the chair", "stage 2: go to the red box"]),
    ("go to the red box before touching the ball", ["stage 1: go to the red box", "stage 2: touch the ball"]),
    ("touch the ball, next go to the red box", ["stage 1: touch the ball", "stage 2: go to the red box"]),
    ("touch the ball first, then go to the red box", ["stage 1: touch the ball", "stage 2: go to the red box"]),
    ("go to the chair after you touch the ball", ["stage 1: touch the ball", "stage 2: go to the chair"]),
    ("go to the big box, then the small one", ["stage 1: go to the big box", "stage 2: go to the small box"]),
    ("go to the box while avoiding the chair, then face the table",
     ["stage 1: go to the box while avoiding the chair", "stage 2: face the table"]),
])
def test_stages_in_the_order_they_are_done(text, lines):
    assert structure(text) == lines


@pytest.mark.parametrize("text, goals", [
    ("go near the red box or the blue crate", ["go near the red box", "go near the blue crate"]),
    ("go to the left or the right of the table", ["go to the left of the table", "go to the right of the table"]),
    ("go to the left or right of the table", ["go to the left of the table", "go to the right of the table"]),
    ("face the chair or touch the green box", ["face the chair", "touch the green box"]),
    ("go to the white or the black chair", ["go to the white chair", "go to the black chair"]),
    ("go to the white or black chair", ["go to the white chair", "go to the black chair"]),
    ("go to the red box or the blue crate, whichever", ["go to the red box", "go to the blue crate"]),
    ("go to either the red box or the blue crate", ["go to the red box", "go to the blue crate"]),
    ("go to the red box or the blue crate, doesn't matter which", ["go to the red box", "go to the blue crate"]),
    ("go near the red box or near the chair", ["go near the red box", "go near the chair"]),
    ("go in front of or behind the table", ["go in front of the table", "go behind the table"]),
    ("go to the box, the chair or the table", ["go to the box", "go to the chair", "go to the table"]),
])
def test_or_multiplies_out_at_every_level(text, goals):
    lines = structure(text)
    assert [line.strip() for line in lines if line.strip().startswith("goal:")] == [f"goal: {g}" for g in goals]


def test_or_in_two_stages_gives_every_combination():
    lines = structure("go to the red box or the crate, then face the chair or the table")
    assert sum(line.startswith("alternative") for line in lines) == 4


def test_an_exception_is_kept_apart_and_one_takes_the_noun_before_it():
    st = analyse_structure(parse("go to any box except the blue one", k=1)[0], load_lexicon(), MAX_STAGES)
    (stages,) = st.choices
    assert stages[0].text() == "go to any box"
    ((label, span), excluded), = st.exceptions.items()
    assert label == "NP" and [e.text() for e in excluded] == ["the blue box"]


def test_a_round_one_parse_is_left_as_it_is():
    tree = parse("go to the red box and face the chair", k=1)[0]
    st = analyse_structure(tree, load_lexicon(), MAX_STAGES)
    assert st.plain and st.choices == ((tree,),)


def test_more_than_six_stages_are_refused_and_counted():
    text = ", then ".join(["go to the box", "the chair", "the table", "the box", "the chair", "the table", "the box"])
    with pytest.raises(TooManyStagesError, match="7 stages.*at most 6"):
        structure(text)


def test_too_many_choices_in_the_words_are_refused_before_grounding():
    text = ", then ".join(["go to the box, the chair or the table"] * 4)
    with pytest.raises(TooManyAlternativesError, match="81"):
        structure(text)


def test_then_is_no_longer_out_of_scope():
    assert parse("go to the box and then face the chair", k=1)


# --------------------------------------------------------------------------- grounding


def explicit_sets(g) -> set[frozenset[tuple]]:
    return {frozenset((c.relation, c.child, c.stage) for c in s if not c.is_implicit_collision)
            for s in g.alternative_sets}


def test_spec_stage_examples_ground_with_their_stages(model):
    w = world("f_warehouse")
    g = ground_instruction(model, "go to the red box, after that the blue crate, and finally the green box", w)
    assert explicit_sets(g) == {frozenset({("proximity", "red_box", 1), ("proximity", "blue_crate", 2),
                                           ("proximity", "green_box", 3)})}
    assert g.stages == 3 and not g.alternatives
    assert all(c.stage is None for c, _ in g.constraints if c.is_implicit_collision)
    g = ground_instruction(model, "before going to the red box, face the yellow chair", w)
    assert explicit_sets(g) == {frozenset({("orientation", "yellow_chair", 1), ("proximity", "red_box", 2)})}


def test_a_while_clause_goes_with_its_verbs_stage(model):
    g = ground_instruction(model, "face the yellow chair, then go to the red box while staying away from the "
                                  "green box", world("f_warehouse"))
    staged = {(c.relation, c.child, c.window, c.stage) for c in g.explicit}
    assert ("proximity", "green_box", "path", 2) in staged and ("orientation", "yellow_chair", "terminal", 1) in staged


def test_a_box_is_every_box_and_except_removes(model):
    w = world("f_relational")
    g = ground_instruction(model, "go to a box", w)
    assert explicit_sets(g) == {frozenset({("proximity", b, None)}) for b in ("red_box_a", "red_box_b", "blue_box")}
    assert g.constraints == g.alternatives[0]
    g = ground_instruction(model, "go to any box other than the blue box", w)
    assert explicit_sets(g) == {frozenset({("proximity", b, None)}) for b in ("red_box_a", "red_box_b")}
    # an exception removes every object it fits: both red boxes, then the blue one: no box is left
    with pytest.raises(NoReferentError, match='nothing is left of "box"'):
        ground_instruction(model, "go to any box except the red one and the blue one", w).answered()


def test_except_leaving_nothing_names_the_noun(model):
    with pytest.raises(NoReferentError, match='nothing is left of "chair"'):
        ground_instruction(model, "go to any chair except the chair", world("f_relational")).answered()


def test_the_box_with_several_boxes_stays_ambiguous(model):
    with pytest.raises(AmbiguousReferenceError, match="several objects"):
        ground_instruction(model, "go to the box", world("f_relational")).answered()


def test_a_box_with_one_box_is_that_box(model):
    g = ground_instruction(model, "go to a ball", world("f_sizes"))
    assert not g.alternatives and {c.child for c in g.explicit} == {"purple_ball"}


def test_more_than_sixteen_alternatives_exit_2_naming_the_count(capsys):
    text = "go to a box or a chair, then touch a box or the table, then face a box"
    assert main(["ground", text, "--scene", str(SCENES / "f_relational.yaml"), "-q"]) == 2
    err = capsys.readouterr().err
    assert "48 alternatives" in err and "at most 16" in err and "Traceback" not in err


def test_identical_alternatives_merge(model):
    g = ground_instruction(model, "go to the red box or the red box", world("f_warehouse"))
    assert not g.alternatives and len(g.alternative_sets) == 1


def test_single_goal_json_is_round_one_json(model, capsys):
    w = world("f_warehouse")
    text = "move near the red box and the blue crate"
    new = ground_instruction(model, text, w).to_json(w)
    old = model.ground(text, w).to_json(w)
    for doc in (new, old):
        doc.pop("parse_ms"), doc.pop("inference_ms")
    assert new == old and "alternatives" not in new
    assert all("stage" not in c for c in new["constraints"])


def test_ground_json_writes_alternatives_and_stages(capsys):
    assert main(["ground", "go to the red box or the yellow chair, then face the green box",
                 "--scene", str(SCENES / "f_warehouse.yaml"), "--json", "-", "-q"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc["alternatives"]) == 2 and doc["constraints"] == doc["alternatives"][0]
    for alt in doc["alternatives"]:
        stages = {c["child"]: c.get("stage") for c in alt if c["relation"] != "contact"}
        assert stages["green_box"] == 2 and set(stages.values()) == {1, 2}


def test_parse_prints_the_stage_and_alternative_structure(capsys):
    assert main(["parse", "go to the red box, then face the chair or the table", "-k", "1"]) == 0
    out = capsys.readouterr().out
    assert "alternative 2:" in out and "stage 2: face the table" in out


def test_eval_compares_alternatives_as_a_set_of_sets(model, tmp_path):
    def case(alts):
        return {"id": "x", "scene": str(SCENES / "f_warehouse.yaml"), "instruction": "go near the red box or the "
                "yellow chair", "alternatives": alts}
    w = world("f_warehouse")
    sets = [[c.to_dict() for c in s] for s in ground_instruction(model, case([])["instruction"], w).alternative_sets]
    f = tmp_path / "c.jsonl"
    f.write_text(json.dumps(case(sets[::-1])) + "\n" + json.dumps({**case(sets[:1]), "id": "y"}) + "\n")
    report = evaluate(model, load_cases(f))
    assert [c["correct"] for c in report["cases"]] == [True, False]
    assert report["cases"][1]["expected_alternatives"] and report["cases"][1]["predicted_alternatives"]


def test_a_case_with_both_fields_keeps_them_consistent(tmp_path):
    f = tmp_path / "c.jsonl"
    c = '{"relation": "proximity", "parent": "base", "child": "red_box"}'
    scene = json.dumps(str(SCENES / "f_warehouse.yaml"))
    f.write_text(f'{{"id": "a", "scene": {scene}, "instruction": "x", "constraints": [], "alternatives": [[{c}]]}}\n')
    with pytest.raises(CaseFormatError, match="differs from the first of 'alternatives'"):
        load_cases(f)
    f.write_text('{"id": "a", "scene": {"objects": []}, "instruction": "x", "alternatives": []}\n')
    with pytest.raises(CaseFormatError, match="non-empty"):
        load_cases(f)


def test_stage_constraints_describe_their_stage():
    assert "stage 2" in Constraint("proximity", "base", "x", stage=2).describe()


# --------------------------------------------------------------------------- corpus B


def test_corpus_b_teaches_stages_and_alternatives_with_sets_the_model_grounds(model):
    from drake_dcg.corpus.generator import default_scene_fn, derive_seed
    from drake_dcg.corpus.staged import FORMS, staged_examples
    from drake_dcg.inference.places import AmbiguousSideError, side_of
    from drake_dcg.scene.schema import parse_scene
    from drake_dcg.symbols import constraints_from_json

    scenes = [default_scene_fn(derive_seed("test-staged", i), 6, "mobile_manipulator") for i in range(8)]
    exs = staged_examples(scenes, seed=3, per_scene=len(FORMS))
    assert {e["template"] for e in exs} >= {"then", "or_vp", "indefinite"}
    for ex in exs:
        assert ex["phrases"] and ex["tree"].startswith("(S ")
        w = WorldModel.from_scene(parse_scene(ex["scene"], "generated"))
        expected = {frozenset(constraints_from_json(a)) for a in ex.get("alternatives", [ex["constraints"]])}
        try:  # the corpus labels the DCG's half-planes; SPEC 9.1 answers with sides
            expected = {frozenset(side_of(c, w, None) for c in s) for s in expected}
        except AmbiguousSideError:
            with pytest.raises(AmbiguousSideError):
                ground_instruction(model, ex["instruction"], w).answered()
            continue
        assert set(ground_instruction(model, ex["instruction"], w).alternative_sets) == expected, ex["instruction"]


def test_unions_experiment_rows_are_exact_and_linear_in_k(model):
    from drake_dcg.experiments.unions import _dcg_row

    rows = {k: _dcg_row(model, k, 1) for k in (1, 4)}
    assert all(r["correct"] for r in rows.values())
    assert rows[4]["alternatives"] == 4 and rows[4]["inferences"] == 5 and rows[1]["inferences"] == 1


def test_held_out_examples_with_alternatives_are_scored_as_sets_of_sets(model):
    """A generated example of alternatives holds them all; evaluate must compare every set
    (it once compared the first alternative alone, so 'go to a box' scored wrong)."""
    from drake_dcg.corpus.generator import default_scene_fn, derive_seed
    from drake_dcg.corpus.staged import staged_examples
    from drake_dcg.inference.examples import Example

    scenes = [default_scene_fn(derive_seed("test-held-out", i), 7, "mobile_manipulator") for i in range(10)]
    exs = [e for e in staged_examples(scenes, seed=5, per_scene=6) if "alternatives" in e][:4]
    assert exs
    examples = [Example.from_dict(e) for e in exs]
    assert all(len(x.expected_sets) == len(e["alternatives"]) for x, e in zip(examples, exs))
    assert Example.from_dict(examples[0].to_dict()).alternatives == examples[0].alternatives
    report = evaluate(model, examples)
    assert report["correct"] == len(exs), [c for c in report["cases"] if not c["correct"]]


@pytest.mark.parametrize("instruction, expected", [
    # SPEC 8.4: "it" is the object named last before it, also in an earlier stage or an opening sentence
    ("go to the red box, then touch it", {("proximity", "red_box", 1), ("contact", "red_box", 2)}),
    ("see the green box? go touch it", {("contact", "green_box", None)}),
    ("see the green box? go touch it, then face the yellow chair",
     {("contact", "green_box", 1), ("orientation", "yellow_chair", 2)}),
])
def test_pronouns_reach_across_stages_and_opening_sentences(model, instruction, expected):
    g = ground_instruction(model, instruction, WorldModel.from_scene(load_scene(default_scene_path())))
    assert {(c.relation, c.child, c.stage) for c in g.explicit} == expected
