"""User lexicon files that used to crash or silently misbehave (issue 14): each is
refused naming the file and entry, or read the way its author meant."""
from __future__ import annotations

import json
import os

import pytest

from drake_dcg.cli import main
from drake_dcg.lexicon import LexiconError, load_lexicon


def lexicon_file(tmp_path, body: str):
    path = tmp_path / "mine.yaml"
    path.write_text("format_version: 1\n" + body + "\n", encoding="utf-8")
    return path


@pytest.mark.parametrize("body, words", [
    ("colors: {teal: '#00ffff'}", ["colors.teal", "numbers"]),
    ("colors: {teal: [0, 1, 2, 1]}", ["colors.teal", "between 0 and 1"]),
    ("types: {basket: {words: [basket], size: 0.4}}", ["types.basket.size", "3 numbers"]),
    ("types: {basket: {words: [basket], size: [a, b, c]}}", ["types.basket.size", "numbers"]),
    ("types: {basket: {words: [basket], size: ['0.4', '0.4', '0.4']}}", ["types.basket.size", "numbers"]),
    ("types: [basket]", ["types", "a mapping"]),
    ("verbs: [go]", ["verbs", "a mapping"]),
    ("types: {basket: {words: ['bas\"ket']}}", ["types.basket.words", "can never be typed"]),
    ("verbs: {go: ['sc\"oot']}", ["verbs.go", "can never be typed"]),
    ("types: {basket: {words: [laundry basket]}}", ["types.basket.words", "several words"]),
    ("types: {crate: {words: [box, crate]}}", ["types.crate.words", "'box'", "type 'box'"]),
    ("types: {basket: {words: [basket]}, hamper: {words: [hamper, basket]}}", ["types.hamper", "'basket'"]),
])
def test_a_bad_lexicon_entry_is_refused_naming_file_and_entry(tmp_path, capsys, monkeypatch, body, words):
    path = lexicon_file(tmp_path, body)
    with pytest.raises(LexiconError) as e:
        load_lexicon(extra=[path])
    for w in [str(path), *words]:
        assert w in str(e.value), (w, str(e.value))
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(path))
    assert main(["ground", "go to the red box", "-q"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and str(path) in err


def _basket_scene(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text("objects:\n  - {name: red_basket, type: basket, color: red, pose: [2, 1, 0]}\n"
                     "  - {name: blue_box, type: box, color: blue, pose: [-2, 1, 0]}\n")
    return scene


@pytest.mark.parametrize("words", ["basket", "[Basket]", "[' basket ']"])
def test_type_words_are_one_word_each_and_lower_case(tmp_path, capsys, monkeypatch, words):
    path = lexicon_file(tmp_path, f"types: {{basket: {{words: {words}, size: [0.5, 0.4, 0.3]}}}}")
    lex = load_lexicon(extra=[path])
    assert lex.types["basket"].words == ("basket",)  # not the letters b, a, s, k, e, t
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(path))
    scene = _basket_scene(tmp_path)
    assert main(["ground", "go to the basket", "--scene", str(scene), "--json", "-"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {c["child"] for c in out["constraints"] if c["window"] == "terminal"} == {"red_basket"}
    assert main(["ground", "go to the red k", "--scene", str(scene), "-q"]) == 2  # 'k' is no word


def test_a_colour_list_adds_to_the_shipped_colours(tmp_path):
    path = lexicon_file(tmp_path, "colors: [Teal, cyan]")
    lex = load_lexicon(extra=[path])
    assert {"red", "teal", "cyan"} <= set(lex.colors)
    assert lex.adjective("teal") is not None


def test_exponent_numbers_in_a_lexicon_are_numbers(tmp_path):
    path = lexicon_file(tmp_path, "types: {basket: {words: [basket], size: [5e-1, 4e-1, 3e-1]}}")
    assert load_lexicon(extra=[path]).types["basket"].size == (0.5, 0.4, 0.3)


@pytest.mark.parametrize("body, where, spelling", [
    ("out_of_scope:\n  - what: stopping or waiting\n    say: give a goal\n    phrases: [stop]\n"
     "    unless_followed_by: [to, on]", "out_of_scope[0].unless_followed_by[1]", "on, yes, y or true"),
    ("prepositions:\n  on: {tags: [IN], relation: near}", "prepositions", "on, yes, y or true"),
    ("verbs: {go: [scoot, off]}", "verbs.go[1]", "off, no, n or false"),
    ("verbs: {go: yes}", "verbs.go", "on, yes, y or true"),
    ("types: {basket: {words: [basket, no]}}", "types.basket.words[1]", "off, no, n or false"),
    ("courtesy: {anywhere: [please, yes]}", "courtesy.anywhere[1]", "on, yes, y or true"),
    ("stage_adverbs: {on: RB}", "stage_adverbs", "on, yes, y or true"),
    ("counts: {no: 2}", "counts", "off, no, n or false"),
])
def test_a_word_yaml_reads_as_a_boolean_is_refused_naming_file_and_entry(tmp_path, monkeypatch, body, where,
                                                                        spelling):
    """issue 11: bare on/off/yes/no in a lexicon file became true/false (a rule's 'on' silently
    read as "true", a preposition keyed True)."""
    path = lexicon_file(tmp_path, body)
    with pytest.raises(LexiconError) as e:
        load_lexicon(extra=[path])
    for w in (str(path), f"{where}:", spelling, "put the word in quotes"):
        assert w in str(e.value), (w, str(e.value))
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(path))
    assert main(["ground", "go to the red box", "-q"]) == 2


def test_quoted_words_and_boolean_flags_are_read_as_meant(tmp_path):
    path = lexicon_file(tmp_path, 'prepositions:\n  "on": {tags: [IN], relation: near, own_word: true}\n'
                                  'verbs: {go: ["off", scoot]}')
    lex = load_lexicon(extra=[path])
    assert lex.preposition("on") is not None and lex.verb_meaning("scoot") == "go"
    assert lex.verb_meaning("off") == "go"


def test_extra_lexicon_adds_a_file_for_the_block_and_restores_the_variable(tmp_path, monkeypatch):
    from drake_dcg.lexicon import extra_lexicon
    path = lexicon_file(tmp_path, "verbs: {go: [mosey]}")  # "scoot" is shipped since SPEC 9.5
    monkeypatch.delenv("DRAKE_DCG_LEXICON", raising=False)
    assert load_lexicon().verb_meaning_in("mosey", ["to"]) is None
    with extra_lexicon(path):
        assert load_lexicon().verb_meaning_in("mosey", ["to"]) == "go"
        with extra_lexicon(path):  # nested: appended, then the outer value comes back
            assert os.environ["DRAKE_DCG_LEXICON"].count(str(path)) == 2
        assert os.environ["DRAKE_DCG_LEXICON"] == str(path)
    assert "DRAKE_DCG_LEXICON" not in os.environ


def test_a_user_file_adds_usage_hints_and_a_bad_one_is_refused(tmp_path):
    from drake_dcg.language.errors import UnparseableError
    from drake_dcg.language.parser import parse
    path = lexicon_file(tmp_path, "usage_hints: {whichever: 'say \"the closest box\" instead'}")
    with pytest.raises(UnparseableError) as e:
        parse("touch whichever box is closest", lexicon=load_lexicon(extra=[path]))
    assert 'say "the closest box" instead' in str(e.value)
    # next_word: the advice when the word after it cannot follow ("the left chair" in the shipped file)
    (tmp_path / "next").mkdir()
    nxt = lexicon_file(tmp_path / "next", "usage_hints: {red: {next_word: 'red describes an object'}}")
    with pytest.raises(UnparseableError) as e:
        parse("touch the red of the box", lexicon=load_lexicon(extra=[nxt]))
    assert '"of" (word 4) cannot follow "touch the red"; red describes an object' in str(e.value)
    (tmp_path / "bad").mkdir()
    bad = lexicon_file(tmp_path / "bad", "usage_hints: {whichever: [a, b]}")
    with pytest.raises(LexiconError, match="usage_hints.whichever: advice"):
        load_lexicon(extra=[bad])
