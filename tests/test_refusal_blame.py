"""Refusals name the real problem, never a word the product reads (SPEC 9.5's name words, 9.8's floor).

The instructions are the development sets' (tests/data/cases/blind/s3_*.jsonl) in the kitchen
scene they were typed for; before inference.blame each was refused 'unknown word "wood"' or
'unknown word "floor"', though "wood" names wood_table and the floor is a surface.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from drake_dcg.cli import main
from drake_dcg.inference import load_model
from drake_dcg.inference.front_end import understand
from drake_dcg.language.errors import UnknownWordError, UnparseableError
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.world import WorldModel

ROOT = Path(__file__).resolve().parents[1]
KITCHEN = ROOT / "tests" / "data" / "cases" / "scenes" / "m_kitchen.yaml"
READ_WORDS = ("wood", "floor")  # wood_table's name word, the floor


@pytest.fixture(scope="module")
def model():
    return load_model(default_model_dir())


@pytest.fixture(scope="module")
def kitchen():
    return WorldModel.from_scene(load_scene(KITCHEN))


def refusal(model, world, text: str) -> ValueError:
    with pytest.raises(ValueError) as e:
        # .answered(): a question asking to confirm a reading without the unknown words (inference.confirm)
        # raises the refusal it replaces, whose message is checked here
        understand(model, text, world).answered()
    return e.value


def never_blames_a_read_word(error: ValueError) -> None:
    for w in READ_WORDS:
        assert f'unknown word "{w}"' not in str(error), str(error)


@pytest.mark.parametrize("text, word, n, start", [
    # dev-59's shape (its own words, "red cup on floor", are read as a put since terse_forms)
    ("red cup under floor", "under", 3, "red cup"),
    # nurse-69's and french-60's shapes (their own second places are read since manipulation_places)
    ("move green can to floor under red box", "under", 6, "move green can to floor"),
    ("Put the red cup on the floor, under the wood table.", "under", 8, "Put the red cup on the floor"),
    # indian-61: gerunds after a motion
    ("You are going to the wood table, picking the blue block, and keeping it on the white counter. "
     "Kindly do it carefully.", "picking", 8, "You are going to the wood table"),
])
def test_a_sentence_whose_only_unknown_words_are_read_names_where_it_stops_being_an_instruction(
        model, kitchen, text, word, n, start):
    e = refusal(model, kitchen, text)
    never_blames_a_read_word(e)
    assert isinstance(e, UnparseableError) and e.position == n - 1
    assert f'"{word}" (word {n}) cannot follow "{start}"; "{start}" alone would be one' in str(e), str(e)


def test_a_verbless_start_is_told_to_begin_with_a_verb(model, kitchen):
    assert 'begin with a verb' in str(refusal(model, kitchen, "red cup under floor"))
    assert 'begin with a verb' not in str(refusal(model, kitchen, "move green can to floor under red box"))


def test_two_steps_run_together_are_told_to_join_them(model, kitchen):
    e = refusal(model, kitchen, "face the wood table go to the floor")
    never_blames_a_read_word(e)
    assert '"go" (word 5) cannot follow "face the wood table"' in str(e)
    assert str(e).endswith('join two steps with "and" or "then"')  # "... and go to the floor" does not ground


@pytest.mark.parametrize("text, named, n", [
    ("put red cup to wood table center", "center", 7),                                 # mandarin-78
    ("put the can on the floor a bit closer to the shelf", "bit", 8),                 # aussie-67's shape
    ("Take the green can and bring it on the wood table, dodging the yellow chair.", "dodging", 12),
])
def test_other_unknown_words_are_named_alone_at_their_place(model, kitchen, text, named, n):
    e = refusal(model, kitchen, text)
    never_blames_a_read_word(e)
    assert isinstance(e, UnknownWordError) and [w for w, _, _ in e.unknown] == [named]
    assert f'unknown word "{named}" at word {n} of' in str(e), str(e)


def test_the_motion_grammars_not_supported_for_picking_up_is_not_added(model, kitchen):
    # mandarin-56's shape (its own words are read since regional_forms): SPEC 9.8 reads picking up;
    # "take ... is not supported" would send the person astray
    e = refusal(model, kitchen, "please take yellow block over wood table")
    never_blames_a_read_word(e)
    assert "not supported" not in str(e) and "is not an instruction the robot reads" in str(e)


def test_the_readings_of_a_question_left_out_say_the_real_problem_once(model, kitchen):
    # both readings of the place fail, each for its own reason, said once ("wood" never unknown);
    # mandarin-69's own words are read since manipulation_places
    e = refusal(model, kitchen, "take the blue block and put it on the wood table next to the tin")
    never_blames_a_read_word(e)
    assert "has 2 readings and none can be done" in str(e)
    assert str(e).count("green_can stands on white_counter") == 1


def test_a_word_not_of_the_scene_is_still_unknown(model, kitchen):
    e = refusal(model, kitchen, "blorp the wood table")  # ("goto" is read since terse_forms)
    assert isinstance(e, UnknownWordError) and [w for w, _, _ in e.unknown] == ["blorp"]


def test_the_cli_refusal_record_has_the_real_problem(capsys):
    assert main(["ground", "move green can to floor under red box", "--scene", str(KITCHEN), "--json", "-"]) == 2
    rec = json.loads(capsys.readouterr().out)
    assert rec["refused"]["kind"] == "unparseable"
    assert '"under" (word 6) cannot follow "move green can to floor"' in rec["refused"]["message"]


@pytest.mark.parametrize("text, used", [("go to the wood chair", "yellow_chair"),
                                        ("put the red cup on the wood shelf", "black_shelf, red_cup")])
def test_a_name_word_on_the_wrong_object_says_what_it_names(model, kitchen, text, used):
    e = refusal(model, kitchen, text)
    never_blames_a_read_word(e)
    assert str(e) == f"'wood' names wood_table, which the instruction read without it does not use (its objects: {used})"


def test_no_start_that_is_an_instruction_says_what_the_read_words_are(model, kitchen):
    e = refusal(model, kitchen, "go to the floor")
    never_blames_a_read_word(e)
    assert '"floor" is the floor, read as a surface to put things on' in str(e)
    assert "no start of it is one" in str(e)
