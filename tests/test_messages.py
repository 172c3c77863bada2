"""Every refusal says what to change (issue 11: blind testers met messages that named the
problem only). Each message class here is checked through the CLI: exit 2, no traceback, and
the words that tell the user what to type instead."""
from __future__ import annotations

import pytest

from drake_dcg.cli import main
from drake_dcg.language.errors import UnparseableError
from drake_dcg.language.parser import parse


def refused(capsys, instruction: str, scene: str = "default") -> str:
    rc = main(["ground", "-q", instruction, "--scene", scene])
    err = capsys.readouterr().err
    assert rc == 2, (rc, err)
    assert "Traceback" not in err
    return err


@pytest.mark.parametrize("instruction, scene, words", [
    # "cannot follow" with the lexicon's usage hint for the word
    ("touch whichever box is closest", "default",
     ['"whichever" (word 2) cannot follow "touch"', 'e.g. "touch the closest box"']),
    ("go to whichever chair is nearest", "living", ['"whichever" (word 3) cannot follow "go to"',
                                                    '"touch the closest box"']),
    ("go there", "default", ['"there" (word 2) cannot follow "go"', 'name an object instead']),
    ("go to one box", "default", ['"one" (word 3)', 'say "any box" or "a box"']),
    # "cannot follow" with an accepted sentence one edit away
    # (sentences no wording family is meant to accept: the grammar grows)
    ("go over the red box", "default", ['"the" (word 3) cannot follow "go over"',
                                        'did you mean "go over to the red box"?']),
    ("go to to the red box", "default", ['did you mean "go to the red box"?']),
    # "cannot follow" / "ends too early" with what may come there
    ("keep away", "default", ['ends too early', 'after "keep away" can come "from"']),
    ("go to the", "default", ['after "go to the" can come', 'an object name']),
    ("come here", "kitchen", ['name an object instead']),
    ("go to the other chair", "kitchen", ['"the other chair" refers to nothing named before it']),  # SPEC 9.4 (one chair: no pair to ask about)
    # never a deletion of a describing word or noun (it would change what is meant)
    ("go to the first box", "default", ['"first" orders goals']),
    # a margin said with "by" (blind probe 6): the hint for the word before the failure
    ("go to the red box while keeping clear of the chair by 0.8 m", "default",
     ['"by" names a place next to an object', 'said with "from"']),
    # distances
    ("go 30 m from the barrel", "yard", ["outside the distances", "give a distance in that range"]),
    ("go 2 from the barrel", "yard", ['"2 m"']),
    # grounding: nothing left after an exception, nothing fitting, a count that does not match
    ("go to any chair except the red one", "kitchen",
     ['nothing is left of "chair"', "(red_chair)", "drop the exception", "drake-dcg scene"]),
    ("go to the green chair", "kitchen", ["fits no object of the scene", "drake-dcg scene"]),
    ("go to the two chairs", "kitchen", ["fits 1 object (red_chair), not 2", "drop the count"]),
])
def test_each_refusal_says_what_to_change(capsys, instruction, scene, words):
    err = refused(capsys, instruction, scene)
    for w in words:
        assert w in err, (w, err)


def test_a_suggestion_is_an_accepted_instruction_and_never_applied_silently():
    with pytest.raises(UnparseableError) as e:
        parse("go behind of the chair")
    assert e.value.nearby == "go behind the chair"
    assert parse(e.value.nearby)  # what is offered parses
    with pytest.raises(UnparseableError) as e:  # the prefix is not offered twice
        parse("go to the red box and")
    assert e.value.nearby is None and e.value.prefix == "go to the red box"
    assert str(e.value).count('"go to the red box"') == 1
    for meant in ("go to the other box", "go to one box"):  # never drops a word's meaning
        with pytest.raises(UnparseableError) as e:
            parse(meant)
        assert e.value.nearby is None, e.value.nearby


@pytest.mark.parametrize("instruction", [
    "walk along the table", "drive through the box",  # between and past are SPEC 9.3's now
    "go under the table", "go inside the crate", "put your gripper above the box",
    "tap the box twice", "go to the box in 5 seconds",
    "don't hit anything", "avoid obstacles",
])
def test_unsupported_requests_are_named_as_such_with_what_to_say(capsys, instruction):
    err = refused(capsys, instruction)
    assert "which is not supported" in err and "(e.g." in err, err
    assert "unknown word" not in err, err


@pytest.mark.parametrize("instruction, word, meant", [
    # SPEC 9.5: "ur", "u", "thx" are lexicon entries now (tests/test_wording.py reads them)
    ("go to the red box n touch it", "n", "and"),
    ("go to the red box, dont touch the chair", "dont", "don't"),
])
def test_a_chat_spelling_is_answered_with_the_words_it_stands_for_and_never_applied(capsys, instruction, word,
                                                                                    meant):
    from drake_dcg.language.errors import UnknownWordError

    # the parser alone names the word with what it stands for, and applies nothing
    with pytest.raises(UnknownWordError) as e:
        parse(instruction)
    assert (word, meant) in [(w, s) for w, _, s in e.value.unknown]
    # the front end reads these two as typing forms since issue 21 (lexicon front_end.abbreviations /
    # contractions: "n" and "dont" have no other reading), so ground answers
    assert main(["ground", instruction, "-q"]) == 0


def test_a_user_lexicon_adds_spellings_and_a_bad_entry_is_refused(tmp_path):
    from drake_dcg.language.errors import UnknownWordError
    from drake_dcg.lexicon import LexiconError, load_lexicon

    good = tmp_path / "chat.yaml"
    good.write_text("format_version: 1\nspellings: {gr8: good}\n", encoding="utf-8")
    assert load_lexicon(extra=[good]).spelling_suggestion("gr8") == "good"
    with pytest.raises(UnknownWordError) as e:
        parse("go to the gr8 box", lexicon=load_lexicon(extra=[good]))
    assert e.value.suggestion == "good"
    bad = tmp_path / "bad.yaml"
    bad.write_text("format_version: 1\nspellings: {gr8: [good]}\n", encoding="utf-8")
    with pytest.raises(LexiconError, match="spellings"):
        load_lexicon(extra=[bad])


@pytest.mark.parametrize("instruction, phrase", [
    ("put the ball in the box", "put the ball"),                   # the grammar cannot take the place words
    ("could you put the red box up on the table", "put the red box"),
    ("place the bottle on the table", "place the bottle"),
])
def test_putting_an_object_somewhere_is_carrying_whatever_the_place_words(instruction, phrase):
    from drake_dcg.language.errors import OutOfScopeError

    with pytest.raises(OutOfScopeError) as e:
        parse(instruction)
    assert (e.value.phrase, e.value.what) == (phrase, "picking up or carrying objects")


@pytest.mark.parametrize("instruction, phrase", [
    ("drive to the far side of the red box", "far side"),
    ("go to the other side of the table", "other side"),
])
def test_a_side_seen_from_the_robot_is_named_with_the_frame_to_use(instruction, phrase):
    from drake_dcg.language.errors import OutOfScopeError

    with pytest.raises(OutOfScopeError) as e:
        parse(instruction)
    assert e.value.phrase == phrase and "own frame" in str(e.value)


@pytest.mark.parametrize("instruction, phrase, instead", [
    # grounded, the negation and the bound read against each other: a wrong answer (blind probe 6)
    ("reach the bottle with your gripper but don't get closer than 40cm to the fridge", "don't",
     '"stay at least 40 cm from the fridge"'),
    ("never go within 1 m of the fridge", "never", '"stay at least 1 m from the fridge"'),
])
def test_a_negated_distance_is_refused_with_the_distance_to_keep(instruction, phrase, instead):
    from drake_dcg.language.errors import OutOfScopeError

    with pytest.raises(OutOfScopeError) as e:
        parse(instruction)
    assert (e.value.phrase, e.value.what) == (phrase, "negated commands") and instead in str(e.value)
    assert parse("go to the sink but don't go near the fridge")  # a negated place stays in scope (SPEC 8.4)
