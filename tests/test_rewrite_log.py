"""The wording rules' shared report and tables (drake_dcg.language.rewrite_log): a rewrite quotes what
was typed, a rewritten phrase keeps its typed span for the rules after it, nothing is reported twice,
and a user lexicon's phrase tables are read (and refused, naming the file and the section) the
same way for every rule module."""
from __future__ import annotations

import pytest

from drake_dcg.language.normalize import _Words, read_request
from drake_dcg.language.rewrite_log import RewriteLog, TokenNotes, report, report_at_first, rewrite_phrases
from drake_dcg.language.tokenize import tokenize
from drake_dcg.lexicon import LexiconError, load_lexicon


def working(text: str) -> _Words:
    return _Words(text, tokenize(text))


def lexicon_with(tmp_path, body: str):
    path = tmp_path / "mine.yaml"
    path.write_text("format_version: 1\n" + body + "\n", encoding="utf-8")
    return path, load_lexicon(extra=[path])


# --------------------------------------------------------------------------- reports

def test_a_rewrite_keeps_the_typed_span_so_a_later_report_quotes_it_whole():
    ws, read_as, ignored = working("pls scoot over to the box"), [], []
    report(ws, 1, 4, ("go", "to"), RewriteLog(read_as, ignored))
    assert [w for _, w in ws.items] == ["pls", "go", "to", "the", "box"]
    assert read_as == [("scoot over to", "go to")]
    assert ws.typed(1, 3) == "scoot over to"  # both new words stand for the three typed ones
    ws = working("pls scoot over to the box")
    report_at_first(ws, 1, 4, ("go", "to"), RewriteLog([], []))
    assert ws.typed(1, 3) == "scoot"  # the register rules' way: every new word is the first typed one


def test_a_rewrite_to_nothing_is_reported_as_ignored_at_its_typed_position():
    ws, read_as, ignored = working("go to the box kindly do"), [], []
    report(ws, 4, 6, (), RewriteLog(read_as, ignored))
    assert [w for _, w in ws.items] == ["go", "to", "the", "box"]
    assert read_as == [] and ignored == [(4, "kindly do")]


def test_a_table_rewrite_is_applied_everywhere_and_reported_each_time():
    ws, read_as = working("scoot over to the box then scoot over to the cone"), []
    rewrite_phrases(ws, ((("scoot", "over", "to"), ("go", "to")),), RewriteLog(read_as, []))
    assert " ".join(w for _, w in ws.items) == "go to the box then go to the cone"
    assert read_as == [("scoot over to", "go to")] * 2


def test_a_reading_that_changes_nothing_or_was_said_is_not_reported_again():
    log = RewriteLog([], [], working("goto the box"))
    log.read("goto", "go to")
    log.read("goto", "go to")
    log.read("box", "box")
    log.drop(2, "box")
    assert log.read_as == [("goto", "go to")] and log.ignored == [(2, "box")]


def test_token_notes_report_a_reading_to_no_words_as_dropped_unless_asked_not_to():
    notes = TokenNotes()
    notes.read(["por", "favor"], [])
    notes.read(["Tisch"], ["table"])
    notes.read(["Tisch"], ["table"])
    assert notes.read_as == [("Tisch", "table")] and notes.ignored == ["por favor"]
    kept = TokenNotes(empty_read_drops=False)
    kept.read(["to"], [])
    assert kept.read_as == [("to", "")] and kept.ignored == []


# --------------------------------------------------------------------------- the lexicon's tables

def test_a_user_lexicons_phrase_tables_are_read_and_every_use_reported(tmp_path):
    _, lex = lexicon_with(tmp_path, "regional: {rewrites: {'Scoot  over to': 'go to', '': 'go'}}\n"
                                    "front_end: {register: {rewrites: {'glide along to': 'go to', ' ': 'go'},"
                                    " trailing: ['ta mate']}}")
    r = read_request("scoot over to the red box", lex)
    assert r.tokens[:2] == ("go", "to") and ("scoot over to", "go to") in r.read_as
    r = read_request("glide along to the red box ta mate", lex)
    assert r.tokens == ("go", "to", "the", "red", "box") and ("glide along to", "go to") in r.read_as


@pytest.mark.parametrize("body, where", [
    ("regional: [a]", "regional: a mapping expected"),
    # a list where the shipped lexicon has a mapping (or the reverse) is refused when the file loads
    ("regional: {rewrites: [a]}", "regional.rewrites: a mapping expected"),
    ("regional: {framing: {a: b}}", "regional.framing: a list expected"),
    ("front_end: {register: [a]}", "front_end.register: a mapping expected"),
    ("front_end: {register: {trailing: x}}", "front_end.register: rewrites (a mapping), skips and trailing"),
    ("learners: [x]", "learners: a mapping expected"),
    ("learners: {ignored: x}", "learners.ignored: a list of phrases expected"),
])
def test_a_malformed_phrase_table_is_refused_naming_the_file_and_the_section(tmp_path, body, where):
    path = tmp_path / "mine.yaml"
    with pytest.raises(LexiconError) as e:  # when the file loads, or when the section is first read
        read_request("go to the red box", lexicon_with(tmp_path, body)[1])
    assert str(path) in str(e.value) and where in str(e.value)
