"""SPEC 9.7: questions instead of refusals, through the API (`understand`, `ground_instruction`)
and the command line (`ground` / `run` with --answer and --json records)."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from drake_dcg.cases import iter_cases
from drake_dcg.cli import main
from drake_dcg.inference import load_model
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.inference.errors import AmbiguousReferenceError
from drake_dcg.inference.evaluate import question_matches
from drake_dcg.inference.front_end import understand
from drake_dcg.inference.questions import MAX_OPTIONS, AnswerError, TooManyReadingsError, refusal_kind
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene, parse_scene
from drake_dcg.world import WorldModel

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "tests" / "data" / "cases"


@pytest.fixture(scope="module")
def model():
    return load_model(default_model_dir())


def world(name: str) -> WorldModel:
    return WorldModel.from_scene(load_scene(CASES / "scenes" / f"{name}.yaml"))


def children(g) -> set[str]:
    return {c.child for c in g.explicit}


def test_a_phrase_fitting_two_objects_asks_naming_each_and_where_it_is(model):
    g = understand(model, "go to the cone", world("yard"))
    q = g.question
    assert g.constraints == () and q is not None
    assert q.text == ("Which cone do you mean: 1 the orange cone on your left (-0.5, 0.8), "
                      "2 the orange cone on your right (-0.5, -0.8)?")
    assert [{c.child for c in o.constraints if c.relation == "proximity"} for o in q.options] == \
        [{"orange_cone"}, {"orange_cone_2"}]


@pytest.mark.parametrize("answer, child", [("2", "orange_cone_2"), ("1", "orange_cone"), ("second", "orange_cone_2"),
                                           ("your left", "orange_cone"), ("the one on the right", "orange_cone_2"),
                                           ("orange_cone_2", "orange_cone_2")])
def test_an_answer_picks_its_option(model, answer, child):
    g = understand(model, "go to the cone", world("yard"), answer=answer)
    assert g.question is None and children(g) == {child}
    assert g.extra["answered"]["given"] == answer


def test_answer_k_gives_option_k_set(model):
    w = world("default")
    q = understand(model, "go to the box", w).question
    for k, option in enumerate(q.options, 1):
        assert understand(model, "go to the box", w, answer=str(k)).constraint_set == \
            frozenset(option.grounding.constraint_set)


def test_colour_and_landmark_answers(model):
    w = world("default")
    assert children(understand(model, "go to the box", w, answer="the red one")) == {"red_box"}
    assert children(understand(model, "go to the box", w, answer="the green one")) == {"green_box"}


def test_an_answer_that_picks_none_or_several_lists_the_options(model):
    w = world("yard")
    with pytest.raises(AnswerError, match="picks none of the options: 1 the orange cone on your left"):
        understand(model, "go to the cone", w, answer="the blue one")
    with pytest.raises(AnswerError, match="fits options 1 and 2"):
        understand(model, "go to the cone", w, answer="the orange one")
    with pytest.raises(AnswerError):
        understand(model, "go to the cone", w, answer="3")


def test_both_frames_of_a_fronted_side_are_asked_in_words(model):
    g = understand(model, "park to the right of the sink", world("kitchen"))
    q = g.question
    assert [o.answer for o in q.options] == ["the sink's own right, which is your left as you face it",
                                             "your right as you look at it"]
    frames = [{c.frame for c in o.constraints if c.relation == "side"} for o in q.options]
    assert frames == [{"object"}, {"viewer"}]
    own = understand(model, "park to the right of the sink", world("kitchen"), answer="its own right")
    seen = understand(model, "park to the right of the sink", world("kitchen"), answer="your right")
    assert {c.frame for c in own.explicit if c.relation == "side"} == {"object"}
    assert {c.frame for c in seen.explicit if c.relation == "side"} == {"viewer"}
    assert understand(model, "park to the right of the sink", world("kitchen"),
                      answer="your left").constraint_set == own.constraint_set  # "your left as you face it"


def test_spelling_readings_that_ground_differently_are_asked(model):
    q = understand(model, "go to the barl", world("yard")).question
    assert q.kind == "spelling" and len(q.options) == 2
    g = understand(model, "go to the barl", world("yard"), answer="barrel")
    assert children(g) == {"blue_barrel"} and g.extra["corrections"] == [{"typed": "barl", "read": "barrel"}]


def test_options_that_conflict_are_left_out_and_said(model):
    w = world("default")
    q = understand(model, "go to the box without going near the blue box", w).question
    assert len(q.options) == 2 and "left out: the big blue box" in q.message()
    g = understand(model, "go to the box without going near the green box and the blue crate", w)
    assert g.question is None and children(g) >= {"red_box"}  # one option left: the answer (exit 0)
    assert len(g.extra["left_out"]) == 2


def test_more_than_eight_readings_asks_to_narrow_it_down():
    scene = {"robot": "mobile_manipulator", "robot_pose": [0, 0, 0], "workspace": [-8, 8, -8, 8],
             "objects": [{"name": f"box_{i}", "type": "box", "color": "red" if i % 2 else "green",
                          "pose": [-6 + 1.3 * i, 5.0, 0.0]} for i in range(MAX_OPTIONS + 1)]}
    w = WorldModel.from_scene(parse_scene(scene, "nine boxes"))
    with pytest.raises(TooManyReadingsError, match="narrow it down by colour .* or place"):
        understand(load_model(default_model_dir()), "go to the box", w)


def test_ground_instruction_asks_and_answered_raises_for_callers_that_cannot_ask(model):
    g = ground_instruction(model, "go to the cone", world("yard"))
    assert g.question is not None and g.constraints == ()
    with pytest.raises(AmbiguousReferenceError) as e:
        g.answered()
    assert e.value.question is g.question
    assert children(ground_instruction(model, "go to the cone", world("yard"), answer="1")) == {"orange_cone"}


def _question_cases():
    # blind7-9 are round 3's first-sight probes: held by their floors in test_blind_probes.py (a
    # refusal some of their question cases accept counts there), not tuned to ask exactly.
    files = [CASES / "round3.jsonl", CASES / "freeform.jsonl", CASES / "questions.jsonl",
             *(CASES / "blind" / f"blind{k}.jsonl" for k in range(1, 7))]
    out = []
    for f in files:
        for line in f.read_text().splitlines():
            if '"question": {' in line:
                d = json.loads(line)
                if "question" in d:
                    out.append((f, d["id"]))
    return out


@pytest.mark.parametrize("path, case_id", _question_cases())
def test_every_question_case_is_asked_with_exactly_its_readings(model, path, case_id, tmp_path):
    line = next(x for x in path.read_text().splitlines() if f'"id": "{case_id}"' in x)
    one = path.parent / f".q_{case_id}.jsonl"  # beside the original: its scene paths are relative to it
    try:
        one.write_text(line + "\n")
        case = next(iter_cases(one))
    finally:
        one.unlink()
    w = WorldModel.from_scene(case.scene)
    q = understand(model, case.instruction, w).question
    assert q is not None and question_matches([o.constraints for o in q.options], case.question)
    for k, option in enumerate(q.options, 1):  # --answer K gives option K's set
        assert understand(model, case.instruction, w, answer=str(k)).constraint_set == option.grounding.constraint_set


def test_cli_ground_asks_exit_2_and_answer_goes_on(capsys):
    assert main(["ground", "go to the cone", "--scene", "yard"]) == 2
    err = capsys.readouterr().err
    assert "question: Which cone do you mean: 1 the orange cone on your left (-0.5, 0.8), 2" in err
    assert main(["ground", "go to the cone", "--scene", "yard", "--answer", "the one on your right"]) == 0
    out = capsys.readouterr()
    assert "base within 0.8 m of orange_cone_2" in out.out
    assert main(["ground", "go to the cone", "--scene", "yard", "--answer", "the blue one"]) == 2
    assert "picks none of the options: 1 the orange cone" in capsys.readouterr().err


def test_cli_json_records_of_a_question_and_a_refusal(capsys):
    assert main(["ground", "go to the cone", "--scene", "yard", "--json", "-"]) == 2
    rec = json.loads(capsys.readouterr().out)
    assert set(rec) == {"schema_version", "instruction", "question"} and rec["schema_version"] == 3
    assert rec["question"]["text"].startswith("Which cone do you mean")
    assert [o["answer"] for o in rec["question"]["options"]] == ["the orange cone on your left (-0.5, 0.8)",
                                                                 "the orange cone on your right (-0.5, -0.8)"]
    assert all(o["constraints"] for o in rec["question"]["options"])
    assert main(["ground", "push the cone", "--scene", "yard", "--json", "-"]) == 2
    rec = json.loads(capsys.readouterr().out)
    assert rec == {"schema_version": 3, "instruction": "push the cone",
                   "refused": {"kind": "cannot-do", "message": rec["refused"]["message"]}}
    assert "push" in rec["refused"]["message"]
    assert main(["ground", "go to the florp", "--json", "-"]) == 2
    assert json.loads(capsys.readouterr().out)["refused"]["kind"] == "unknown-word"


def test_cli_run_asks_too_and_takes_the_answer(capsys):
    assert main(["run", "go to the cone", "--scene", "yard", "--no-sim", "-q"]) == 2
    assert "Which cone do you mean" in capsys.readouterr().err
    assert main(["run", "go to the cone", "--scene", "yard", "--no-sim", "--answer", "1", "--json", "-"]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert {c["child"] for c in rec["constraints"] if c["relation"] == "proximity"} == {"orange_cone"}


def test_refusal_kinds_follow_the_error_class():
    from drake_dcg.language.errors import CannotDoError, QuestionError

    assert refusal_kind(QuestionError("where is it?")) == "question"
    assert refusal_kind(CannotDoError("push", 0, "push it")) == "cannot-do"


@pytest.mark.slow
def test_tutorial_11_answers_a_question_inside_a_running_simulation(tmp_path, capsys, monkeypatch):
    import runpy
    import sys

    monkeypatch.setattr(sys, "argv", ["x", "--test", "--out", str(tmp_path)])
    runpy.run_path(str(ROOT / "tutorials" / "11_answer_a_question.py"), run_name="__main__")
    out = capsys.readouterr().out
    assert '"go to the cone" -> question: Which cone do you mean: 1 the orange cone on your left' in out
    assert "planner while it waits: idle (no constraints)" in out  # waiting for an answer plans nothing
    assert 'answer "the one on your right" -> base within 0.8 m of orange_cone_2 at the end' in out
    assert "question now: (none)" in out and "planner: done" in out


# -- issue 22, round 3: manipulation, "the other X", wording -------------------------------------

def _moved(option):
    return {(c.relation, c.parent, c.child) for c in option.constraints if c.relation in ("holding", "on")}


def test_a_choice_of_objects_to_pick_up_is_asked_each_option_a_whole_set(model):
    w = world("q_two_tables")
    for text in ("pick up a block", "pick up the block"):
        q = understand(model, text, w).question
        assert q.text == ("Which block do you mean: 1 the blue block on the white table (-2.0, 1.2), "
                          "2 the yellow block on your left (1.0, 2.0)?"), text
        assert [_moved(o) for o in q.options] == [{("holding", "gripper", "blue_block")},
                                                  {("holding", "gripper", "yellow_block")}]
        g = understand(model, text, w, answer="the yellow one")
        assert g.question is None and g.constraint_set == q.options[1].grounding.constraint_set
        assert {c.child for c in g.explicit} == {"yellow_block"}
    q = understand(model, "pick up the cup or the can", w).question
    assert q.text.startswith("Which one do you mean: 1 the red cup on the orange table (2.0, 0.2), "
                             "2 the green can on your right (0.0, -1.5)")
    assert {c.child for c in understand(model, "pick up the cup or the can", w, answer="the can").explicit} == \
        {"green_can"}


def test_putting_on_one_of_two_tables_is_asked_with_a_pick_up_and_a_put_in_each_option(model):
    w = world("q_two_tables")
    q = understand(model, "put the can on the table", w).question
    assert q.text == ("Which table do you mean: 1 the orange table with the cup on it (2.0, 0.0), "
                      "2 the white table with the blue block on it (-2.0, 1.0)?")
    assert [_moved(o) for o in q.options] == [
        {("holding", "gripper", "green_can"), ("on", "green_can", "orange_table")},
        {("holding", "gripper", "green_can"), ("on", "green_can", "white_table")}]
    g = understand(model, "put the can on the table", w, answer="the white one")
    assert ("on", "green_can", "white_table") in {(c.relation, c.parent, c.child) for c in g.explicit}
    # two phrases at once: the options are the combinations, and the question names both
    q = understand(model, "put the block on the table", w).question
    assert q.text.startswith("Which block and which table do you mean: 1 the blue block") and len(q.options) == 4


def test_a_reading_that_cannot_be_done_is_left_out_and_none_left_is_a_refusal_of_its_kind(model):
    w = world("m_pantry")  # the cup rests on a 1.2 m table: out of reach whichever table it goes to
    with pytest.raises(ValueError, match="has 2 readings and none can be done") as e:
        understand(model, "put the cup on the table", w)
    assert refusal_kind(e.value) == "too-high"
    g = understand(model, "pick up the block", w)  # the green block has the blue one on it: one reading left
    assert g.question is None and {c.child for c in g.explicit} == {"blue_block"}
    assert "green" in g.extra["left_out"][0]["answer"]


def test_a_side_of_a_fronted_object_for_a_placed_object_is_asked_and_answered(model):
    w = world("m_kitchen")
    q = understand(model, "put the red cup to the left of the yellow chair", w).question
    assert q is not None and q.kind == "side"
    g = understand(model, "put the red cup to the left of the yellow chair", w, answer="its own left")
    assert {(c.parent, c.frame) for c in g.explicit if c.relation == "side"} == {("red_cup", "object")}


def test_the_other_x_with_none_named_before_is_asked_between_the_two(model):
    w = world("living")  # two white chairs, nothing named before "the other"
    q = understand(model, "stay away from the ball and go to the other white chair", w).question
    assert q is not None and q.text.startswith("Which chair do you mean: 1 the white chair")
    assert [{c.child for c in o.constraints if c.relation == "proximity" and c.expression == "active"}
            for o in q.options] == [{"white_chair"}, {"white_chair_2"}]
    g = understand(model, "stay away from the ball and go to the other white chair", w, answer="2")
    assert {c.child for c in g.explicit} == {"red_ball", "white_chair_2"}
    q = understand(model, "go to the other one", world("yard")).question  # the yard's one pair: the cones
    assert q is not None and len(q.options) == 2
    with pytest.raises(ValueError, match="refers to nothing named before it"):
        understand(model, "go to the other one", w)  # the living room has two pairs: which is unclear
    # named before and ambiguous: asked once, and the other one follows from the answer
    g = understand(model, "go to the white chair and then the other one", w, answer="1")
    assert {(c.child, c.stage) for c in g.explicit} == {("white_chair", 1), ("white_chair_2", 2)}


def test_side_and_spelling_questions_read_as_a_person_asks(model):
    q = understand(model, "go to the left of the sofa", world("living")).question
    assert q.text == ("By 'the left of the sofa', do you mean 1 the sofa's own left, which is your right as you "
                      "face it, or 2 your left as you look at it?")
    q = understand(model, "go to the barl", world("yard")).question
    assert q.text == "By 'barl', do you mean 1 'ball' or 2 'barrel'?"


@pytest.mark.parametrize("answer, frame", [("your left", "object"), ("your right", "viewer"),
                                           ("its own right", "object"), ("the sink's right", "object"),
                                           ("as you see it", "viewer"), ("the right as I see it", "viewer"),
                                           ("from where you are", "viewer"), ("your left as you face it", "object")])
def test_frame_answers(model, answer, frame):
    g = understand(model, "park to the right of the sink", world("kitchen"), answer=answer)
    assert {c.frame for c in g.explicit if c.relation == "side"} == {frame}


@pytest.mark.parametrize("answer, child", [("the nearer one", "orange_cone"), ("the 2nd", "orange_cone_2"),
                                           ("the one at (1.5, -0.8)", "orange_cone_2"),
                                           ("the left one", "orange_cone"), ("option 1", "orange_cone")])
def test_more_answers_a_person_gives(model, answer, child):
    scene = {"robot": "mobile_manipulator", "robot_pose": [-3.0, 0.3, 0.0], "workspace": [-6, 6, -6, 6],
             "objects": [{"name": "orange_cone", "type": "cone", "color": "orange", "pose": [-0.5, 0.8, 0.0]},
                         {"name": "orange_cone_2", "type": "cone", "color": "orange", "pose": [1.5, -0.8, 0.0]}]}
    w = WorldModel.from_scene(parse_scene(scene, "two cones"))
    assert children(understand(model, "go to the cone", w, answer=answer)) == {child}


@pytest.mark.parametrize("scene, text, answer, child", [
    ("living", "go to the white chair", "the one closest to the table", "white_chair"),
    ("living", "go to the white chair", "the chair near the ball", "white_chair"),  # 2.2 m from it, the other 4.5 m
    ("living", "go to the white chair", "the one further away", "white_chair"),
    ("q_two_tables", "pick up the block", "the one on the floor", "yellow_block"),
    ("q_two_tables", "put the can on the table", "the table in front of you", "orange_table"),
])
def test_answers_by_another_object_the_floor_and_ahead(model, scene, text, answer, child):
    g = understand(model, text, world(scene), answer=answer)
    assert child in {c.child for c in g.explicit}


def test_the_other_block_after_a_pick_up_is_never_the_block_named(model):
    w = world("q_two_tables")  # the words before "the other" are no whole instruction: read from the words
    g = understand(model, "put the yellow block on the white table, then pick up the other block", w)
    assert ("holding", "blue_block", 3) in {(c.relation, c.child, c.stage) for c in g.explicit}
    with pytest.raises(ValueError, match="already holds yellow_block"):  # the other one: the blue block
        understand(model, "pick up the yellow block, then put the other block on the white table", w)


# -- where a place after "on S" attaches (SPEC 9.7, 9.8) ----------------------------------------

ATTACH = "grab the blue block and put it on the counter next to the tin"


def _placed(option) -> set[tuple[str, str, str]]:
    return {(c.relation, c.parent, c.child) for c in option.constraints
            if c.relation in ("on", "proximity") and c.parent == "blue_block"}


def test_a_place_attaching_to_the_surface_or_to_the_verb_is_asked_with_both_readings(model):
    q = understand(model, ATTACH, world("m_kitchen")).question
    assert q is not None and q.kind == "attachment"
    assert q.text == ("By 'on the counter next to the tin', do you mean 1 next to the tin, on the surface the tin "
                      "stands on, or 2 anywhere on the counter that is next to the tin?")
    # the verb's reading writes no on(): the tin stands on the counter, so next to it is on it (9.8)
    assert [_placed(o) for o in q.options] == [{("proximity", "blue_block", "green_can")},
                                               {("on", "blue_block", "white_counter")}]


@pytest.mark.parametrize("answer, k", [("1", 0), ("2", 1), ("next to the tin", 0), ("beside the tin", 0),
                                       ("i mean next to it", 0), ("the tin", 0), ("on the counter", 1),
                                       ("anywhere on the counter is fine", 1), ("the counter", 1)])
def test_an_attachment_answer_picks_its_reading(model, answer, k):
    w = world("m_kitchen")
    q = understand(model, ATTACH, w).question
    g = understand(model, ATTACH, w, answer=answer)
    assert g.question is None and g.constraint_set == q.options[k].grounding.constraint_set


def test_an_attachment_answer_naming_both_places_picks_none(model):
    with pytest.raises(AnswerError, match="1 next to the tin"):
        understand(model, ATTACH, world("m_kitchen"), answer="somewhere else")


def test_the_verb_reading_is_left_out_when_the_place_is_not_on_that_surface(model):
    scene = {"robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "workspace": [-4, 4, -4, 4], "objects": [
        {"name": "orange_table", "type": "table", "color": "orange", "size": [0.8, 1.2, 0.75], "pose": [2.0, 0.0, 0.0]},
        {"name": "yellow_chair", "type": "chair", "color": "yellow", "pose": [2.0, -1.0, 0.0]},
        {"name": "red_cup", "type": "cup", "color": "red", "pose": [2.0, 0.2, 0.0], "rests_on": "orange_table"},
        {"name": "green_can", "type": "can", "color": "green", "pose": [0.0, -1.5, 0.0]}]}
    w = WorldModel.from_scene(parse_scene(scene, "a table by a chair"))
    # the chair stands on the floor: next to it is not on the table, so one reading is left: the answer
    g = understand(model, "put the can on the table next to the chair", w)
    assert g.question is None
    assert {(c.relation, c.parent, c.child) for c in g.explicit if c.parent == "green_can"} == {
        ("on", "green_can", "orange_table")}
    assert "yellow_chair stands on the floor" in g.extra["left_out"][0]["reason"]
    # the cup stands on the table: both readings, asked
    q = understand(model, "put the can on the table next to the cup", w).question
    assert q is not None and len(q.options) == 2


def test_a_terse_attachment_with_a_second_phrase_asks_once_leaving_out_what_cannot_be(model):
    """gamer-71 (blind10): "next to block" with two blocks; the yellow one is on the floor, so
    the verb's reading is the blue one's and no 'which block' is asked on top."""
    g = understand(model, "put cup on table next to block", world("m_kitchen"))
    q = g.question
    assert q is not None and q.text.startswith("By 'on the table next to the block', do you mean 1 next to the "
                                               "block") and len(q.options) == 2
    assert [{(c.relation, c.child) for c in o.constraints if c.parent == "red_cup"} for o in q.options] == [
        {("proximity", "blue_block")}, {("on", "wood_table")}]
    assert "yellow_chair" not in q.message() and "yellow_block stands on the floor" in q.message()


def test_right_before_a_second_place_only_stresses_it(model):
    q = understand(model, "put the blue block on the table right by the red cup", world("m_kitchen")).question
    assert q is not None and "'on the table right by the red cup'" in q.text
    assert {frozenset((c.relation, c.child) for c in o.constraints if c.parent == "blue_block")
            for o in q.options} == {frozenset({("proximity", "red_cup")}), frozenset({("on", "wood_table")})}


def test_cli_attachment_question_record_and_answer(capsys):
    scene = str(CASES / "scenes" / "m_kitchen.yaml")
    assert main(["ground", ATTACH, "--scene", scene, "--json", "-"]) == 2
    rec = json.loads(capsys.readouterr().out)
    assert [o["answer"] for o in rec["question"]["options"]] == [
        "next to the tin, on the surface the tin stands on", "anywhere on the counter that is next to the tin"]
    assert main(["ground", ATTACH, "--scene", scene, "--answer", "on the counter", "--json", "-"]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert {(c["relation"], c["child"]) for c in rec["constraints"] if c["parent"] == "blue_block"} == {
        ("on", "white_counter")}


def test_the_language_grounder_asks_on_its_question_port_and_reads_its_answer_port(model):
    """SPEC 9.7 in the Drake diagram: while the instruction asks, the `question` output holds it
    and the constraints are empty (nothing planned); an answer on the `answer` input goes on."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    from drake_dcg.scene.build import add_scene_to_builder, hold_robot_still
    from drake_dcg.systems import LanguageGrounder

    scene = load_scene(CASES / "scenes" / "m_kitchen.yaml")
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    hold_robot_still(builder, parts)
    grounder = LanguageGrounder.AddToBuilder(builder=builder, model=model, parts=parts, scene=scene)
    builder.ExportInput(grounder.instruction_input, "instruction")
    builder.ExportInput(grounder.answer_input, "answer")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ctx = simulator.get_mutable_context()
    diagram.GetInputPort("instruction").FixValue(ctx, ATTACH)
    diagram.GetInputPort("answer").FixValue(ctx, "")
    simulator.Initialize()  # the initialization event grounds the instruction: it asks
    gctx = grounder.GetMyContextFromRoot(ctx)
    q = grounder.question_output.Eval(gctx)
    assert q.text.startswith("By 'on the counter next to the tin', do you mean") and len(q.options) == 2
    assert grounder.constraints_output.Eval(gctx).constraints == ()  # waiting: nothing to plan
    diagram.GetInputPort("answer").FixValue(ctx, "anywhere on the counter")
    simulator.AdvanceTo(0.1)  # the next check reads the answer
    assert grounder.question_output.Eval(gctx).text == ""  # answered: no question left
    spec = grounder.constraints_output.Eval(gctx)
    assert {(c.relation, c.child) for c in spec.constraints if c.parent == "blue_block"} == {("on", "white_counter")}, \
        (spec, grounder.error_output.Eval(gctx))


@pytest.mark.parametrize("text, place", [
    ("Put the blue block on the counter, next to the tin.", "on the counter next to the tin"),
    ("pick up the blue block, then put it on the counter next to the tin", "on the counter next to the tin"),
    ("place the blue block onto the counter beside the tin", "onto the counter beside the tin"),
    ("put the blue block on the counter near the tin please", "on the counter near the tin"),
])
def test_the_attachment_question_is_asked_however_it_is_typed(model, text, place):
    q = understand(model, text, world("m_kitchen")).question
    assert q is not None and q.kind == "attachment" and f"By '{place}', do you mean 1 " in q.text
    assert {frozenset((c.relation, c.child) for c in o.constraints if c.parent == "blue_block")
            for o in q.options} == {frozenset({("proximity", "green_can")}), frozenset({("on", "white_counter")})}


def test_a_side_as_the_second_place_is_the_verbs_reading_when_no_counter_is_on_that_side(model):
    # "the counter to the left of the tin" names no counter (the tin stands on it): one reading left
    g = understand(model, "put the blue block on the counter to the left of the tin", world("m_kitchen"))
    assert g.question is None
    assert {(c.relation, c.child) for c in g.explicit if c.parent == "blue_block"} == {
        ("proximity", "green_can"), ("side", "green_can")}
    assert g.extra["left_out"][0]["answer"] == "anywhere on the counter that is to the left of the tin"


NAMED = "take the green can and put it on the wood table next to the red cup"


def _nurse_61_options() -> list[frozenset]:
    """nurse-61's two readings (s3_nurse.jsonl), as the case file holds them."""
    from drake_dcg.symbols import constraints_from_json

    line = next(x for x in (CASES / "blind" / "s3_nurse.jsonl").read_text().splitlines() if '"nurse-61"' in x)
    return [frozenset(constraints_from_json(o, "question.options")) for o in json.loads(line)["question"]["options"]]


@pytest.mark.parametrize("typed", [NAMED, "take green can then put on wood table next to red cup"])
def test_an_attachment_question_reads_the_name_words_of_its_options_and_answer_picks_each(model, typed):
    """nurse-61 in SPEC words: "wood" is a word of wood_table's name only (SPEC 9.5). The place
    is asked (9.7) before the words are read, so each reading is grounded with the name word read
    too; without it both readings were refused ("has 2 readings and none can be done")."""
    w = world("m_kitchen")
    g = understand(model, typed, w)
    q = g.question
    assert q is not None and q.kind == "attachment", g
    assert q.text == ("By 'on the wood table next to the red cup', do you mean 1 next to the red cup, on the surface "
                      "the red cup stands on, or 2 anywhere on the wood table that is next to the red cup?")
    assert {frozenset(o.constraints) for o in q.options} == set(_nurse_61_options())
    assert g.extra["by_name"] == [{"typed": "wood", "name": "wood_table"}]  # said with the question
    for answer, k in (("1", 0), ("2", 1), ("next to the red cup", 0), ("on the wood table", 1)):
        a = understand(model, typed, w, answer=answer)
        assert a.question is None and a.constraint_set == q.options[k].grounding.constraint_set, answer
        assert a.extra["by_name"] == [{"typed": "wood", "name": "wood_table"}], answer


def test_a_name_word_no_reading_fits_is_refused_with_each_readings_reason_not_unknown_word(model):
    """ "on the wood table next to the tin": the tin stands on the white counter, so neither
    reading is about the wood table; each reason says why, and "wood" is never called unknown."""
    with pytest.raises(ValueError) as e:
        understand(model, "take the blue block and put it on the wood table next to the tin", world("m_kitchen"))
    msg = str(e.value)
    assert "has 2 readings and none can be done" in msg and "unknown word" not in msg
    assert "green_can stands on white_counter" in msg
    assert "'wood' names wood_table, which this reading does not use (its objects: blue_block, white_counter)" in msg


def test_cli_names_the_name_word_with_the_attachment_question_and_answers_it(capsys):
    scene = str(CASES / "scenes" / "m_kitchen.yaml")
    assert main(["ground", NAMED, "--scene", scene]) == 2
    err = capsys.readouterr().err
    assert "read 'wood' as naming wood_table" in err and "question: By 'on the wood table next to the red cup'" in err
    assert main(["ground", NAMED, "--scene", scene, "--answer", "1", "--json", "-"]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert {(c["relation"], c["child"]) for c in rec["constraints"] if c["parent"] == "green_can"} == {
        ("proximity", "red_cup")}
