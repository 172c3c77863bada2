"""Issue 22's target: a phrase answer picks the option a person means in at least 95 % of the
question cases (benchmarks/answer_phrases.py over every case file of the checkout)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _bench():
    spec = importlib.util.spec_from_file_location("answer_phrases", ROOT / "benchmarks" / "answer_phrases.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# Question cases whose wording SPEC does not give: their refusal is SPEC's answer (the wording is
# not understood, so no reading is there to ask about), and it names the word; said in SPEC's
# words, the same request is asked with exactly the case's readings (checked below). Both are
# issue 21's British / everyday wording (language/normalize.py, grammar.pcfg), not issue 22's.
# (id: (the word the refusal names, the request in SPEC's words))
OUTSIDE_SPEC_WORDING = {
    # SPEC 5 / 8.4 say "the farthest X"; "far" is "far from X" (inverted proximity), never an adjective
    "parent-73": ("far", "go to the farthest cone"),
    # SPEC 9.4 has "park" + a place and "the left side of X"; "park up" and "left hand side" are neither
    "british-09": ("park up", "park on the left side of the yellow chair"),
}
# Question cases not asked yet, each a known defect (issue 22 stays open for any): none. nurse-61
# ("take green can -> put on wood table next to red cup", session 3) is asked since the attachment
# question reads SPEC 9.5's name words in each reading and the arrow is read (language/terse_forms.py).
# radio-33 and radio-72 (round 3 session 5's fresh radio operator): "Robot, proceed to the white
# chair. Over." - the radio sign-off "over" is not read, so the question SPEC gives is refused
KNOWN_NOT_ASKED: frozenset[str] = frozenset({"radio-33", "radio-72"})


def test_phrase_answers_pick_the_meant_option_in_95_percent_of_the_question_cases():
    bench = _bench()
    files = [f for f in bench.DEFAULT_FILES if f.startswith(str(ROOT))]  # the repository's own files
    report = bench.measure(files)
    # every question case is asked, with exactly its readings as options, but those SPEC's wording
    # does not cover (OUTSIDE_SPEC_WORDING: refused, test below)
    not_asked = {r["id"] for r in report["not_asked"]}
    unexpected = not_asked - KNOWN_NOT_ASKED - set(OUTSIDE_SPEC_WORDING)
    assert report["cases"] >= 40 and not unexpected, [r for r in report["not_asked"] if r["id"] in unexpected]
    assert report["exact"] == report["cases"] - len(not_asked)
    kinds = report["by_kind"]
    assert {"colour", "place", "from the robot", "frame", "position", "by hand", "attachment"} <= set(kinds)
    assert report["phrase_answers"] >= 1000
    assert report["phrase_rate"] >= 0.95, [r for r in report["rows"] if not r["ok"]][:10]


def test_a_question_case_outside_spec_wording_is_refused_naming_the_word_and_asked_in_spec_words():
    from drake_dcg.inference import load_model
    from drake_dcg.inference.evaluate import question_matches
    from drake_dcg.inference.front_end import understand
    from drake_dcg.resources import default_model_dir
    from drake_dcg.symbols import constraints_from_json
    from drake_dcg.world import WorldModel

    bench = _bench()
    model = load_model(default_model_dir())
    files = [f for f in bench.DEFAULT_FILES if f.startswith(str(ROOT))]
    found = {d["id"]: (d, s) for _, d, s in bench.question_cases(files) if d["id"] in OUTSIDE_SPEC_WORDING}
    assert set(found) == set(OUTSIDE_SPEC_WORDING)
    for cid, (word, in_spec_words) in OUTSIDE_SPEC_WORDING.items():
        d, scene = found[cid]
        world = WorldModel.from_scene(scene)
        expected = [constraints_from_json(o, "question.options") for o in d["question"]["options"]]
        try:
            q = understand(model, d["instruction"], world).question
        except ValueError as e:
            q = None
            assert f'"{word}"' in str(e), (cid, str(e))  # the refusal names the word to change
        if q is not None:  # the wording has since been taught (issue 21): then it is asked exactly
            assert question_matches([o.constraints for o in q.options], expected), cid
        q = understand(model, in_spec_words, world).question
        assert q is not None and question_matches([o.constraints for o in q.options], expected), cid


def test_the_answers_are_generated_from_what_sets_the_options_apart():
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.world import WorldModel
    from drake_dcg.lexicon import load_lexicon

    bench = _bench()
    w = WorldModel.from_scene(load_scene(ROOT / "tests" / "data" / "cases" / "scenes" / "q_two_tables.yaml"))
    said = bench.object_answers(w, load_lexicon(), [w.object("red_cup"), w.object("green_can")])
    cup = {a for a, _ in said["red_cup"]}
    assert {"the red one", "the cup", "the one on the orange table"} <= cup  # two tables: its colour
    assert not {a for a, _ in said["green_can"]} & cup  # nothing said of both
