"""A refusal only for unknown words (or word order) asks to confirm the reading that leaves out
the fewest goal-free words (SPEC 9.5's tried suggestion as a 9.7 question; inference.confirm):
exit 2 until an answer picks it, never a part naming an object or a distance left out."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from helpers import SCENES, world

from drake_dcg.cli import main
from drake_dcg.inference.dialogue import Dialogue
from drake_dcg.inference.front_end import understand
from drake_dcg.inference.questions import AnswerError
from drake_dcg.language.errors import UnknownWordError, UnparseableError

KITCHEN = SCENES / "m_kitchen.yaml"
# (a comment about the speaker before the request, "Im fixin to sweep ...", is now ignored at exit 0
# by language.colloquial_forms; exclamations the lexicon lacks still ask)
SWEEP = "blimey crikey, put that little yellow block on the shelf"
LEFT_OUT = "blimey crikey"
MEANT = "put that little yellow block on the shelf"


@pytest.fixture(scope="module")
def kitchen():
    return world("m_kitchen")


def placed(g) -> set[tuple[str, str, str]]:
    return {(c.relation, c.parent, c.child) for c in g.explicit}


def test_unknown_words_around_a_readable_request_ask_to_confirm_naming_every_unknown_word(model, kitchen):
    g = understand(model, SWEEP, kitchen)
    q = g.question
    assert q is not None and q.kind == "confirm" and g.constraints == ()
    assert [o.answer for o in q.options] == [MEANT]
    assert q.options[0].dropped == (LEFT_OUT,)
    for word in ("blimey", "crikey"):  # SPEC 9.5: every such word at once
        assert f"'{word}'" in q.text
    assert q.text.startswith("I do not know ") and f"Did you mean 1: '{MEANT}'" in q.text
    assert placed(q.options[0].grounding) == {("holding", "gripper", "yellow_block"),
                                              ("on", "yellow_block", "black_shelf")}


@pytest.mark.parametrize("answer", ["1", "yes", "Yes please", "ok", MEANT])
def test_an_answer_takes_the_reading_and_says_what_it_left_out(model, kitchen, answer):
    g = understand(model, SWEEP, kitchen, answer=answer)
    assert g.question is None
    assert placed(g) == {("holding", "gripper", "yellow_block"), ("on", "yellow_block", "black_shelf")}
    assert g.extra["answered"]["answer"] == MEANT
    assert LEFT_OUT in g.extra["ignored"]
    from drake_dcg.inference.front_end import notes

    assert f"left out, as the answer confirmed: '{LEFT_OUT}'" in notes(g)


@pytest.mark.parametrize("answer", ["no", "2", "the red cup"])
def test_an_answer_that_picks_no_reading_is_refused(model, kitchen, answer):
    with pytest.raises(AnswerError):
        understand(model, SWEEP, kitchen, answer=answer)


def test_yes_takes_nothing_when_several_readings_are_offered(model, kitchen):
    from drake_dcg.inference.questions import Option, Question

    g = understand(model, SWEEP, kitchen).question.options[0].grounding
    q = Question("?", (Option("a", g), Option("b", g)), kind="confirm")
    with pytest.raises(AnswerError):
        q.pick("yes")
    assert q.pick("2").answer == "b"


@pytest.mark.parametrize("text", [
    "go to the table, then blorp the red cup",          # the unknown verb's object would get another role
    "go to the table, then blorp zorp the red cup",     # a run of unknown words as one
    "go to the credenza",                                # an unknown word heading a noun phrase may be an object
    "go to the table lamp",                              # ... also after a noun that describes it
    "go halfway to the table",                           # an amount of the way
    "go 2 fernlengths from the table",                   # the distance's unit
    "gehe zur roten Kiste",                              # the verb left out: the rest would be "go to" it
    "go to the table and",                               # the words run out: something is missing
    "touch only the red cup",                            # a restriction
    "touch the red cup x2",                              # a number of times
    "go to the red cup too",                             # "too" may be "two"
    "put red cup to wood table center",                  # a part of the table, said without an article
    "touch the green can - then back off",               # a particle: "back" alone means another motion
    "red cup and green can, change their place",         # a possessive pronoun names its objects
    "go to yellow chair and stand parallel to it",       # the relation itself
])
def test_a_part_naming_an_object_a_distance_or_a_prohibition_is_never_left_out(model, kitchen, text):
    with pytest.raises((UnknownWordError, UnparseableError)):
        understand(model, text, kitchen)


@pytest.mark.parametrize("text", [
    "go to the red box and circle it",                   # an unknown verb of a pronoun: its object phrase
    "go to the red box and hug it",
    "go to the red box and sniff it",
])
def test_an_unknown_word_before_a_pronoun_is_never_left_out(model, kitchen, text):
    with pytest.raises(UnknownWordError):
        understand(model, text, kitchen)


@pytest.mark.parametrize("text", [
    "go to the red box, then behind flibber",            # a place
    "go to the red box, on your left flibber",           # a side
    "go to the red box, facing away flibber",            # an orientation
    "go to the chair but stay away flibber",             # a keep-away
    "go to the chair, i'd stay on the left",             # a side to keep to
    "park diagonally behind the chair",                  # an unknown word modifying a place: another region
    "go to the chair and reverse",                       # an unknown verb: a whole clause of its own
])
def test_a_place_a_side_an_orientation_a_keep_away_or_a_verb_is_never_left_out(model, text):
    with pytest.raises((UnknownWordError, UnparseableError)):
        understand(model, text, world("default"))


def test_a_refusal_whose_reading_without_the_words_does_not_ground_stays_a_plain_refusal(model, kitchen):
    with pytest.raises(UnknownWordError) as e:
        understand(model, "please frobnicate", kitchen)  # "please" alone gives no goal
    assert "frobnicate" in str(e.value)


def test_the_readings_of_fewest_words_left_out_are_the_options(model, kitchen):
    # ("bout 2 feet" is now read as "about 2 feet": language.colloquial_forms)
    q = understand(model, "go stand crikey 2 feet from the table", kitchen).question
    assert [(o.answer, o.dropped) for o in q.options] == [("go stand 2 feet from the table", ("crikey",))]
    assert q.kind == "confirm" and q.unknown == ("crikey",)


def test_cli_asks_exit_2_with_the_question_record_and_answer_goes_on(tmp_path, capsys):
    out = tmp_path / "q.json"
    assert main(["ground", SWEEP, "--scene", str(KITCHEN), "--json", str(out)]) == 2
    err = capsys.readouterr().err
    assert "question: I do not know 'blimey', 'crikey'." in err
    rec = json.loads(out.read_text())
    assert set(rec) == {"schema_version", "instruction", "question"} and rec["schema_version"] == 3
    q = rec["question"]
    assert q["kind"] == "confirm" and q["unknown"] == ["blimey", "crikey"]
    assert q["refused"]["kind"] == "unknown-word" and '"blimey"' in q["refused"]["message"]
    (option,) = q["options"]
    assert option["answer"] == MEANT and option["dropped"] == [LEFT_OUT]
    assert {(c["relation"], c["child"]) for c in option["constraints"] if c["relation"] != "contact"} == \
        {("holding", "yellow_block"), ("on", "black_shelf")}

    for answer in ("1", "yes"):
        done = tmp_path / f"g{answer}.json"
        assert main(["ground", SWEEP, "--scene", str(KITCHEN), "--answer", answer, "--json", str(done)]) == 0
        g = json.loads(done.read_text())
        assert [{k: v for k, v in c.items() if k != "probability"} for c in g["constraints"]] == \
            option["constraints"]
        assert {(c["relation"], c["child"]) for c in g["constraints"] if c["relation"] != "contact"} == \
            {("holding", "yellow_block"), ("on", "black_shelf")}
        assert LEFT_OUT in g["ignored"]
        assert "left out, as the answer confirmed" in capsys.readouterr().err

    bad = tmp_path / "bad.json"
    assert main(["ground", SWEEP, "--scene", str(KITCHEN), "--answer", "no", "--json", str(bad)]) == 2
    assert json.loads(bad.read_text())["refused"]["kind"] == "answer"


def test_cli_a_plain_refusal_stays_a_refused_record(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["ground", "go to the table, then blorp the red cup", "--scene", str(KITCHEN),
                 "--json", str(out)]) == 2
    rec = json.loads(out.read_text())
    assert "question" not in rec and rec["refused"]["kind"] == "unknown-word"


def test_the_shell_asks_and_yes_takes_the_reading(model, kitchen):
    d = Dialogue(model)
    turn = d.turn(SWEEP, kitchen)
    assert turn.kind == "question" and turn.question.kind == "confirm"
    done = d.turn("yes", kitchen)
    assert done.kind == "grounding"
    assert placed(done.grounding) == {("holding", "gripper", "yellow_block"), ("on", "yellow_block", "black_shelf")}
