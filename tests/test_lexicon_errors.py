"""A user lexicon file whose section has another shape than the lexicon it adds to (a list
where a mapping is expected) is refused naming the file, the section and the shape expected,
never a bare traceback (STYLE: bad input)."""
from __future__ import annotations

import pytest

from drake_dcg.cli import main
from drake_dcg.lexicon import LexiconError, load_lexicon


def lexicon_file(tmp_path, body: str):
    path = tmp_path / "mine.yaml"
    path.write_text("format_version: 1\n" + body + "\n", encoding="utf-8")
    return path


@pytest.mark.parametrize("body, section, expected, got", [
    ("learners: {words: [x]}", "learners.words", "a mapping expected", "got a list"),
    ("learners: [x]", "learners:", "a mapping expected", "got a list"),
    ("learners: {ignored: {x: y}}", "learners.ignored", "a list expected", "got a mapping"),
    ("regional: {rewrites: [y]}", "regional.rewrites", "a mapping expected", "got a list"),
    ("front_end: [x]", "front_end:", "a mapping expected", "got a list"),
])
def test_a_section_shaped_unlike_the_lexicon_is_refused_naming_file_and_section(
        tmp_path, capsys, monkeypatch, body, section, expected, got):
    path = lexicon_file(tmp_path, body)
    with pytest.raises(LexiconError) as e:
        load_lexicon(extra=[path])
    for w in (str(path), section, expected, got):
        assert w in str(e.value), (w, str(e.value))
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(path))
    assert main(["ground", "go to the red box", "-q"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "AttributeError" not in err
    assert str(path) in err and section in err


def test_a_section_of_the_right_shape_is_added_to_the_shipped_one(tmp_path):
    added = lexicon_file(tmp_path, "learners: {words: {Dutch: {tafel: table}}}")
    lex = load_lexicon(extra=[added])
    assert lex.raw["learners"]["words"]["Dutch"] == {"tafel": "table"}
    assert lex.raw["learners"]["words"]["German"]["tisch"] == "table"  # the shipped words stay
