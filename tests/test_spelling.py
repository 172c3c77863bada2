"""SPEC 9.5: words the lexicon lacks. Typos and vowel-dropped abbreviations are read as lexicon
or scene words when they are no word of English and exactly one reading grounds; every
correction is reported; suggestions in refusals are grounded first; real words are never
offered other words."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from drake_dcg.inference.front_end import understand, vocabulary
from drake_dcg.language import spelling
from drake_dcg.language.errors import UnknownWordError
from drake_dcg.lexicon import load_lexicon

from helpers import world

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "tests" / "data" / "cases" / "scenes"


@pytest.fixture(scope="module")
def vocab():
    return vocabulary(load_lexicon(), world("kitchen"))


@pytest.mark.parametrize("typed, read", [
    ("sinc", "sink"), ("botle", "bottle"), ("yelow", "yellow"), ("teh", "the"),
    ("tabel", "table"), ("chiar", "chair"),          # a swap of neighbours is one edit
    ("yelo", "yellow"),                              # two edits: the lexicon word has six letters
    ("grn", "green"), ("tbl", "table"), ("frdg", "fridge"), ("cntr", "counter"), ("frm", "from"),
])
def test_typos_and_vowel_dropped_words_have_readings(vocab, typed, read):
    assert read in spelling.readings(typed, vocab)


@pytest.mark.parametrize("word", ["top", "off", "way", "so", "want", "washing", "sine", "stop"])
def test_words_of_english_are_not_typos(vocab, word):
    assert spelling.is_english(word) and spelling.readings(word, vocab) == ()


def test_two_edits_only_for_long_words(vocab):
    assert "chair" not in spelling.readings("cxaxr", vocab)   # two edits from a five-letter word
    assert spelling.allowed_edits("chair") == 1 and spelling.allowed_edits("bottle") == 2


def test_the_floor_sits_between_typos_and_words():
    for typo in ("sinc", "teh", "botle", "tbl", "grn", "frdg", "cntr", "yelow"):
        assert spelling.english_count(typo) < spelling.ENGLISH_FLOOR
    for word in ("top", "off", "way", "so", "want"):
        assert spelling.english_count(word) >= spelling.ENGLISH_FLOOR


@pytest.mark.parametrize("scene, text, typed, read, child", [
    ("kitchen", "go to the sinc", "sinc", "sink", "white_sink"),
    ("kitchen", "go to the frdg", "frdg", "fridge", "white_fridge"),
    ("default", "go to the yelow chair", "yelow", "yellow", "yellow_chair"),
    ("kitchen", "go to teh botle", "teh", "the", "green_bottle"),
])
def test_a_correction_grounds_and_is_reported(model, scene, text, typed, read, child):
    g = understand(model, text, world(scene))
    assert {c.child for c in g.explicit} == {child}
    assert {"typed": typed, "read": read} in g.extra["corrections"]
    assert g.instruction == text  # the record keeps what was typed


def test_grn_box_then_the_chair(model):
    g = understand(model, "grn box then the chair", world("default"))
    assert {(c.child, c.stage) for c in g.explicit} == {("green_box", 1), ("yellow_chair", 2)}
    assert g.extra["corrections"] == [{"typed": "grn", "read": "green"}]


def test_readings_that_ground_differently_exit_2_naming_both(model):
    # "barl" is one edit from "ball" and two from "barrel": the yard has a ball and a barrel
    # SPEC 9.7: a question with both readings as options
    q = understand(model, "go to the barl", world("yard")).question
    assert [o.answer for o in q.options] == ["'barl' as 'ball'", "'barl' as 'barrel'"] or \
        [o.answer for o in q.options] == ["'barl' as 'barrel'", "'barl' as 'ball'"]
    with pytest.raises(ValueError, match="'barl' as 'ball'"):
        understand(model, "go to the barl", world("yard")).answered()


def test_only_readings_that_ground_count(model):
    # "barl" in the living room: it has a ball and no barrel, so one reading grounds
    g = understand(model, "go to the barl", world("living"))
    assert {c.child for c in g.explicit} == {"red_ball"}
    assert g.extra["corrections"] == [{"typed": "barl", "read": "ball"}]


def test_english_words_get_no_suggestion(model):
    with pytest.raises(UnknownWordError) as e:
        understand(model, "go to the top of the red box", world("default"))
    assert e.value.unknown[0][0] == "top" and e.value.suggestion is None
    assert "did you mean" not in str(e.value)


def test_a_suggestion_that_does_not_ground_is_not_offered(model):
    # "cne" reads as "cone", but the default scene has no cone: nothing grounds, nothing offered
    with pytest.raises(UnknownWordError) as e:
        understand(model, "go to the cne", world("default"))
    assert "did you mean" not in str(e.value)


def test_the_word_list_loads_only_for_an_unknown_word(tmp_path):
    code = ("from drake_dcg.inference import load_model; from drake_dcg.resources import default_model_dir;"
            "from drake_dcg.scene.schema import load_scene; from drake_dcg.world import WorldModel;"
            "from drake_dcg.inference.front_end import understand; from drake_dcg.language import spelling;"
            f"w = WorldModel.from_scene(load_scene({str(SCENES / 'default.yaml')!r})); m = load_model(default_model_dir());"
            "understand(m, 'go to the red box', w); a = spelling._english.cache_info().currsize;"
            "understand(m, 'go to the rde box', w); b = spelling._english.cache_info().currsize;"
            "print(a, b)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["0", "1"]


def test_corrections_reach_the_json_and_stderr(tmp_path):
    out = tmp_path / "g.json"
    r = subprocess.run([sys.executable, "-m", "drake_dcg", "ground", "go to the sinc", "--scene",
                        str(SCENES / "kitchen.yaml"), "--json", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "read 'sinc' as 'sink'" in r.stderr
    assert json.loads(out.read_text())["corrections"] == [{"typed": "sinc", "read": "sink"}]
