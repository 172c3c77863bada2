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


# --- refmsg (session 5): every refusal names the word or object to change (issue 21's target) ---

def test_word_numbers_count_the_words_the_message_quotes_also_in_its_also_clause():
    # french-69's shape: the numbers came from the tokens with the full stop ("cup . don't"), one
    # past the words quoted; indian-67's from a re-read clause ("and hold it ..."), five short
    also = '"don\'t" (word 6) asks for negated commands, which is not supported: use "avoid X"'
    e = UnknownWordError("let", 7, None, "take the red cup do n't let it fall", (("fall", 9, None),), also=also)
    assert 'unknown word "let" at word 7; unknown word "fall" at word 9' in str(e), str(e)
    assert 'also, "don\'t" (word 5) asks for negated commands' in str(e), str(e)
    e = UnknownWordError("anywhere", 7, None, "pick up the red cup and hold it do n't keep it anywhere hold only",
                         also='"don\'t" (word 4) asks for negated commands')
    assert 'unknown word "anywhere" at word 13 of' in str(e) and '"don\'t" (word 9)' in str(e), str(e)


def test_a_clause_naming_a_phrase_not_quoted_gives_no_number_rather_than_a_wrong_one():
    e = UnknownWordError("blorp", 0, None, "blorp the table", also='"around" (word 2) asks for moving')
    assert 'also, "around" asks for moving' in str(e), str(e)


def test_the_word_numbers_of_a_refusal_through_the_front_end_point_at_the_words(model, kitchen):
    e = refusal(model, kitchen, "Take the red cup. Don't let it fall.")
    words = e.instruction.split()
    assert words[6] == "let" and words[4] == "do"
    assert 'unknown word "let" at word 7' in str(e) and '"don\'t" (word 5)' in str(e), str(e)


@pytest.mark.parametrize("text, says", [
    # chef-14: SPEC 9.8 moves objects; the chair is too wide and heavy, and the message says so
    ("move the chair", "cannot pick up yellow_chair: yellow_chair is 0.50 m wide; the gripper opens 0.14 m"),
    # a graspable object with no place to put it: what to add
    ("move the red cup", 'to move red_cup, say where to put it'),
    # teen-48's shape: where the sentence stops being an instruction, as typed
    ("grab the cup but dont knock over the blue block", '"but" (word 4) cannot follow "grab the cup"'),
])
def test_a_request_to_move_an_object_is_never_told_picking_up_is_not_supported(model, kitchen, text, says):
    e = refusal(model, kitchen, text)
    assert "not supported" not in str(e) and says in str(e), str(e)


def test_a_chair_too_big_to_pick_up_is_a_not_graspable_refusal(capsys):
    assert main(["ground", "move the chair", "--scene", str(KITCHEN), "--json", "-"]) == 2
    rec = json.loads(capsys.readouterr().out)
    assert rec["refused"]["kind"] == "not-graspable" and "0.50 m wide" in rec["refused"]["message"]


def test_a_verbless_put_names_the_object_and_offers_put_only_when_it_grounds(model, kitchen):
    # chef-16: a bare object phrase is "go to" it (SPEC 9.4); the message says how to move it
    e = refusal(model, kitchen, "green can on the wood table next to the cup")
    offered = 'did you mean "put green can on the wood table next to the cup"?'
    assert 'to move the green can, begin with "put"' in str(e) and offered in str(e), str(e)
    understand(model, "put green can on the wood table next to the cup", kitchen)  # the offer grounds
    # "put yellow block beside on the red box" does not ground, so it is not offered ("X up on Y",
    # chef-26, is now a verbless put itself: language.colloquial_forms)
    e = refusal(model, kitchen, "yellow block beside on the red box")
    assert "did you mean" not in str(e) and '"put the yellow block on ..." to move it' in str(e), str(e)
    assert '"beside" (word 3) cannot follow "yellow block"' in str(e)


def test_a_verb_the_front_end_read_is_not_told_to_begin_with_a_verb(model, kitchen):
    # protocol-79: "Retrieve" is read as "pick up"; the word to change is "do" (word 5)
    e = refusal(model, kitchen, "Retrieve the yellow block; do not under any circumstances approach within 0.5 m "
                                "of the red box.")
    assert '"do" (word 5) cannot follow "Retrieve the yellow block"' in str(e) and "begin with a verb" not in str(e)


def test_the_start_is_never_an_unknown_word(model, kitchen):
    # protocol-08: "your starting position" is SPEC 9.2's start; x, = and y are what to change
    e = refusal(model, kitchen, "Touch the yellow chair with the gripper, then return to your starting position "
                                "(x = 0, y = 0).")
    assert isinstance(e, UnknownWordError) and [w for w, _, _ in e.unknown] == ["x", "=", "y", "="]
    assert 'unknown word "start"' not in str(e)


def test_putting_in_an_object_names_it_as_a_container(model, kitchen):
    e = refusal(model, kitchen, "put the blue block in the red cup")  # southern-71
    assert "uses the red cup as a container" in str(e) and "containers are not modelled" in str(e)


def test_a_refusal_quoting_the_words_as_read_says_what_was_typed_for_them(model, kitchen):
    # chef-31: "off" was read as "from", and "go to" put before "to the yellow chair"
    e = refusal(model, kitchen, "to the yellow chair, stay a metre off it")
    assert '"off" as "from"' in str(e) and '"go to" added' in str(e), str(e)


def _case_world(set_name: str, case_id: str) -> WorldModel:
    from drake_dcg.scene.schema import parse_scene

    path = ROOT / "tests" / "data" / "cases" / "blind" / set_name
    case = next(c for c in map(json.loads, path.read_text(encoding="utf-8").splitlines()) if c["id"] == case_id)
    return WorldModel.from_scene(parse_scene(case["scene"], case_id))


@pytest.mark.parametrize("set_name, case_id, text, says", [
    ("blind5.jsonl", "blind5-62", "I would like you to go to the cone on your right, then carry on to the black pipe "
     "and touch it.", '"carry" (word 14) is read as moving an object'),
    ("blind6.jsonl", "blind6-23", "Navigate to either the sink or the fridge, your pick, and touch it.",
     '"pick" (word 10) is read as moving an object'),
])
def test_a_verb_read_as_moving_in_the_part_not_read_is_named(model, set_name, case_id, text, says):
    e = refusal(model, _case_world(set_name, case_id), text)
    assert says in str(e) and "not supported" not in str(e), str(e)


def test_a_verbless_sentence_that_places_nothing_is_not_told_to_put(model, kitchen):
    # chef-51 / chef-80's shapes: no placement, so no "put the yellow chair on ..."; the grammar's
    # own message stays, with what it read for what was typed
    for text in ("yellow chair - the side nearest the shelf", "BEHIND! back up a metre"):
        e = refusal(model, kitchen, text)
        assert "put the" not in str(e) and "(as typed: " in str(e), str(e)


def test_a_word_the_front_end_wrote_is_never_blamed_as_typed(model, kitchen):
    # southern-58: "from the counter" is read as "off the counter"; "off" was never typed
    e = refusal(model, kitchen, "move the green can from the counter over to the table")
    assert 'unknown word "off"' not in str(e), str(e)
    assert "move the green can from the counter over to the table" in str(e)


def test_an_unknown_word_error_never_says_picking_up_is_not_supported(model, kitchen):
    # voice-48: "take" (word 1) was added as "asks for picking up or carrying objects, which is
    # not supported", which SPEC 9.8 makes untrue; the unknown word stays named
    e = refusal(model, kitchen, "take the read cup off the table and put it on there counter.")
    assert 'unknown word "off" at word 5' in str(e) and "not supported" not in str(e), str(e)


# -- refmsg2: out-of-scope claims that are untrue, calls to the robot, the word that stops a sentence

@pytest.mark.parametrize("set_name, case_id, text, says", [
    # "thru" is read as "through", and "through the cones" is no form of SPEC 9.3's
    ("s4_southern.jsonl", "southern-51", "first the green ball, then thru the cones, then the hammer, then the "
     "barrel, good boy", ['"thru" (word 6), read as "through"', '"go through the gap between X and Y"']),
    ("blind9.jsonl", "teen-26", "go thru the cones dont hit them thx",
     ['"thru" (word 2)', 'did you mean "go through the gap between the cones dont hit them thx"?']),
    # a hedge before the distance is named with the place word
    ("blind9.jsonl", "teen-33", "go like 2m past the hammer",
     ['"past" (word 4)', '"go past X"', '"like" (word 2) hedges the distance',
      "a distance beyond a place passed, which is not supported"]),
    # what SPEC 9.3 gives no meaning is said as such, with the forms it reads (tests/test_messages.py)
    ("blind6.jsonl", "blind6-49", "Drive through the gap between the two cones and stop about 1m past them.",
     ['"past" (word 13)', "a distance beyond a place passed, which is not supported"]),
])
def test_between_through_past_are_never_said_to_be_unsupported(model, set_name, case_id, text, says):
    e = refusal(model, _case_world(set_name, case_id), text)
    assert "asks for a place between" not in str(e), str(e)
    for s in says:
        assert s in str(e), (s, str(e))


def test_a_did_you_mean_for_a_place_word_is_offered_only_when_it_grounds(model):
    world = _case_world("blind9.jsonl", "teen-26")
    e = refusal(model, world, "go thru the cones dont hit them thx")
    offered = str(e).split('did you mean "')[1].split('"?')[0]
    assert understand(model, offered, world).constraint_set  # the offer is an instruction the robot reads


@pytest.mark.parametrize("set_name, case_id, text, says", [
    # parent-62: "like" hedges the distance; "about" offered because it grounds
    ("blind12.jsonl", "parent-62", "stop like 50cm in front of the couch",
     ['"like" (word 2) is no place: it hedges the distance', 'did you mean "stop about 50cm in front of the couch"?']),
    # russian-41: the place word is named, and the distance is told to go before the place
    ("s4_russian.jsonl", "russian-41", "drive between two cones and stop after them 1 meter",
     ['"after" (word 7) does not begin a place', '"1 meter" (words 9-10) goes before the place']),
])
def test_stop_before_words_that_are_no_place_names_them_not_stopping(model, set_name, case_id, text, says):
    e = refusal(model, _case_world(set_name, case_id), text)
    assert "asks for stopping" not in str(e) and "not supported" not in str(e), str(e)
    for s in says:
        assert s in str(e), (s, str(e))


def test_a_call_with_no_comma_after_it_no_longer_makes_the_rest_a_comment(model):
    # southern-03: "Now honey I want you to ..." once read "I want you to ..." as a comment naming the
    # box (blame.vocative_blamed then named the call); language.colloquial_forms now reads the
    # leading "now" and the call as goal-free, so the request itself is read
    world = _case_world("s4_southern.jsonl", "southern-03")
    g = understand(model, "Now honey I want you to go touch that green box", world)
    assert "honey" in " ".join(g.extra["ignored"])
    assert any(c.relation == "contact" and c.expression == "active" for c in g.constraint_set)


def test_calls_left_out_before_unknown_words_are_named_and_the_request_part_offered(model):
    world = _case_world("s4_southern.jsonl", "southern-01")
    # (southern-01's own comment, "my grandson set you up this mornin ...", is now ignored by
    # language.colloquial_forms; words nothing reads stand in for it)
    e = refusal(model, world, "Well hey there sugar, zorble the quux, go on over to that red box would ya")
    assert isinstance(e, UnknownWordError) and '"sugar"' in str(e) and "calls to the robot" in str(e), str(e)
    e = refusal(model, world, "my grandson reckons you can do it, go to the red box")
    assert isinstance(e, UnknownWordError) and 'unknown word "grandson"' in str(e)
    assert 'which begins at "go" (word 8 as typed)' in str(e) and 'did you mean "go to the red box"?' in str(e)


def test_a_sentence_no_start_of_which_is_read_names_the_one_word_that_stops_it(model, kitchen):
    # southern-58: "no start of it is one" said nothing to change; "over" is the word
    e = refusal(model, kitchen, "move the green can from the counter over to the table")
    assert '"over" (word 8) stops it' in str(e), str(e)
    assert 'did you mean "move the green can from the counter to the table"?' in str(e), str(e)
    assert understand(model, "move the green can from the counter to the table", kitchen).constraint_set
