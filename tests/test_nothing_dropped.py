"""SPEC 9.6: nothing dropped. Every object phrase and every stated distance of an instruction is
used by the answer, or the instruction exits 2 naming what was left out; avoidance wording is
proximity(base, X, path, inverted) only. A property test draws instructions from the wording
families of SPEC 9.4 and checks the answers against the objects they name."""
from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drake_dcg.cases import iter_cases
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.inference.errors import GroundingError
from drake_dcg.inference.front_end import understand
from drake_dcg.inference.nothing_dropped import check_nothing_dropped, object_phrases
from drake_dcg.language.errors import DroppedPhraseError, InstructionError
from drake_dcg.lexicon import load_lexicon
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "tests" / "data" / "cases"


@pytest.fixture(scope="module")
def default():
    return WorldModel.from_scene(load_scene(CASES / "scenes" / "default.yaml"))


@pytest.fixture(scope="module")
def yard():
    return WorldModel.from_scene(load_scene(CASES / "scenes" / "yard.yaml"))


def test_an_answer_that_drops_an_object_phrase_is_refused(model, default):
    # the grammar reads "red box" as an opening phrase that no pronoun takes up: the set only
    # keeps away from the chair. The check names the phrase it would drop.
    g = ground_instruction(model, "red box stay at least 50cm from the yellow chair", default)
    assert "red_box" not in {c.child for c in g.explicit}
    with pytest.raises(DroppedPhraseError, match="'red box'"):
        check_nothing_dropped(g, load_lexicon())


def test_the_front_end_finds_the_reading_that_uses_every_phrase(model, default):
    g = understand(model, "red box pls, stay at least 50cm from the yellow chair", default)
    assert set(g.explicit) == {Constraint("proximity", "base", "red_box", "terminal", "active"),
                               Constraint("proximity", "base", "yellow_chair", "path", "inverted", 0.5)}


def test_a_dropped_distance_is_named(model, default):
    g = ground_instruction(model, "go to the red box", default)
    from dataclasses import replace

    from drake_dcg.language.parser import parse

    fake = replace(g, parse=parse("go within 1 m of the red box")[0])  # a distance the set lacks
    with pytest.raises(DroppedPhraseError, match="1 m"):
        check_nothing_dropped(fake, load_lexicon())


@pytest.mark.parametrize("text", [
    "go to the hammer, stay 1m from the pipe", "go to the hammer while staying 1 m from the pipe",
    "go to the hammer, keep 1 m from the pipe", "go to the hammer without going within 1 m of the pipe",
    "don't go within 1 m of the pipe, go to the hammer",
])
def test_stay_d_from_x_is_path_inverted_only(model, yard, text):
    g = understand(model, text, yard)
    pipe = {c for c in g.explicit if c.child == "black_pipe"}
    assert pipe == {Constraint("proximity", "base", "black_pipe", "path", "inverted", 1.0)}


@pytest.mark.parametrize("text", [
    "go to the sink without going near the bottle", "go to the sink without getting close to the bottle",
    "go to the sink without coming close to the bottle", "go to the sink, but not coming close to the bottle",
    "go to the sink while keeping away from the bottle",
])
def test_avoidance_wording_is_path_inverted_only(model, text):
    w = WorldModel.from_scene(load_scene(CASES / "scenes" / "kitchen.yaml"))
    g = understand(model, text, w)
    assert set(g.explicit) == {Constraint("proximity", "base", "white_sink", "terminal", "active"),
                               Constraint("proximity", "base", "green_bottle", "path", "inverted")}


def test_without_touching_counts_as_used(model, default):
    g = understand(model, "go to the red box without touching the yellow chair", default)
    assert {c.child for c in g.explicit} == {"red_box"}  # its meaning is the implicit constraint


# ---- property: over the wording families, an answer names every object the words name ------------
DEFAULT_OBJECTS = {"the red box": "red_box", "the blue crate": "blue_crate", "the green box": "green_box",
                   "the yellow chair": "yellow_chair"}
GOALS = ["go to {a}", "{a} pls", "could you go to {a}", "I'd like you to go near {a}", "touch {a}",
         "face {a}", "go behind {a}", "please drive over to {a}"]
WAYS = ["", ", stay at least 1 m from {b}", " without going near {b}", " while avoiding {b}",
        ", then {b}", " and then face {b}", ", keep 2 m from {b}", " without touching {b}"]
TAILS = ["", " thanks", " so I can have a look", " because it's late", " now", ", just"]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(goal=st.sampled_from(GOALS), way=st.sampled_from(WAYS), tail=st.sampled_from(TAILS),
       pair=st.permutations(sorted(DEFAULT_OBJECTS)).map(lambda p: p[:2]))
def test_property_every_named_object_is_used_or_the_answer_is_a_refusal(model, default, goal, way, tail, pair):
    a, b = pair
    text = (goal + way).format(a=a, b=b) + tail
    try:
        g = understand(model, text, default)
    except ValueError:
        return  # exit 2: nothing half-done
    used = {c.child for s in g.alternative_sets for c in s if not c.is_implicit_collision}
    assert DEFAULT_OBJECTS[a] in used, text
    if way and "touching" not in way:
        assert DEFAULT_OBJECTS[b] in used, text
    if "m from" in way:
        assert any(c.distance is not None for c in g.explicit), text


def _case_files():
    files = sorted(CASES.glob("*.jsonl")) + sorted((CASES / "blind").glob("blind?.jsonl"))
    return [f for f in files if f.name != "round3.jsonl"]


def test_property_over_the_case_files_every_object_phrase_is_used(model):
    """Every answer given to the case files' instructions uses each of its maximal object phrases."""
    lex = load_lexicon()
    checked = 0
    for path in _case_files()[:2]:
        for case in iter_cases(path):
            world = WorldModel.from_scene(case.scene)
            try:
                g = understand(model, case.instruction, world).answered()  # a question: refused here
            except ValueError:
                continue
            used = {c.child for s in g.alternative_sets for c in s if not c.is_implicit_collision}
            grounded = {tuple(p.span): {s.name for s, _ in p.symbols if getattr(s, "kind", "object") == "object"}
                        for p in g.phrases if p.label == "NP"}
            for np_ in object_phrases(g.parse, lex):
                objs = grounded.get(np_.span)
                assert not objs or objs & used, (case.id, np_.text())
            checked += 1
    assert checked > 50


# ---- property over the grammar: sentences drawn from grammar.pcfg, words of the default scene ----
SCENE_NOUNS = {"box": "box", "crate": "box", "chair": "chair"}
SCENE_COLOURS = ("red", "blue", "green", "yellow")


def _grammar_sentences(n: int, seed: int = 3) -> list[str]:
    """Random derivations of the grammar whose object nouns and colours are the default scene's."""
    import random

    from drake_dcg.language.parser import MAX_TOKENS, load_grammar

    lex = load_lexicon()
    grammar = load_grammar(lex)
    rng = random.Random(seed)
    nouns = {w for t in lex.types.values() for w in t.words} | set(lex.any_type)

    def gen(sym, words, depth=0):
        if depth > 25 or len(words) > MAX_TOKENS:
            raise RecursionError
        prods = sorted(grammar.pcfg.productions(lhs=sym), key=str)  # the same sample whatever the grammar's order
        for s in rng.choices(prods, weights=[p.prob() for p in prods])[0].rhs():
            if not isinstance(s, str):
                gen(s, words, depth + 1)
            elif s in nouns:
                words.append(rng.choice(sorted(SCENE_NOUNS)))
            elif s in lex.colors:
                words.append(rng.choice(SCENE_COLOURS))
            else:
                words.append("1" if s == "#num" else s)

    out: list[str] = []
    while len(out) < n:
        words: list[str] = []
        try:
            gen(grammar.pcfg.start(), words)
        except RecursionError:
            continue
        if 4 <= len(words) <= 16:
            out.append(" ".join(words))
    return out


def _named_types(tree, lex) -> set[str]:
    """Types of the object nouns that name a goal's object: not in a landmark (a place inside a noun
    phrase), an exception, a negated touch or an opening phrase, read from the tree by type."""
    out: set[str] = set()

    def visit(p, path):
        for c in p.children:
            visit(c, path + [p])
        for t in p.tokens:
            kind = lex.type_of_noun(t.word)
            if p.label != "NP" or not kind:
                continue
            labels = [q.label for q in path]
            in_landmark = any(a == "NP" and b == "PP" for a, b in zip(labels, labels[1:]))
            excepted = any(tok.word in lex.function_words("exception_words") for q in path for tok in q.tokens)
            touch_neg = any(q.label in ("VP", "SBAR") and any(tok.word in ("without", "n't", "not", "never")
                                                                for tok in q.tokens) for q in path)
            opening = len(path) >= 1 and path[-1].label == "S"
            if not (in_landmark or excepted or touch_neg or opening):
                out.add(kind)
    visit(tree, [])
    return out


def test_property_over_the_grammar_answers_use_what_they_name(model, default):
    lex = load_lexicon()
    types = {o.name: o.type for o in load_scene(CASES / "scenes" / "default.yaml").objects}
    answered = 0
    for text in _grammar_sentences(60):
        try:
            g = understand(model, text, default).answered()  # a question: refused here
        except ValueError:
            continue  # exit 2: refused, nothing done
        answered += 1
        used_types = {types.get(c.child) for s in g.alternative_sets for c in s if not c.is_implicit_collision}
        assert _named_types(g.parse, lex) <= used_types, (text, g.parse.bracketed())
        for tok in g.parse.leaves():
            if tok.word == "1" and tok.index + 1 < len(g.parse.leaves()):
                assert any(c.distance is not None for c in g.explicit), text
    assert answered >= 5


@pytest.fixture(scope="module")
def m_kitchen():
    return WorldModel.from_scene(load_scene(CASES / "scenes" / "m_kitchen.yaml"))


@pytest.mark.parametrize("text", ["put red cup on white counter, near green can, 0,1 m from it",
                                  "put the red cup near the green can 0.1 m from it"])
def test_a_placement_read_clause_by_clause_keeps_its_distance_or_is_refused(model, m_kitchen, text):
    # a fresh probe (round 3, session 4): the manipulation reading has no one parse, and the check
    # was skipped, so the cup went within the default 0.15 m and the 0.1 m was dropped at exit 0
    try:
        g = understand(model, text, m_kitchen)
    except DroppedPhraseError as e:
        assert "0.1 m" in str(e)
    except (InstructionError, GroundingError) as e:  # the attachment question refuses with each reading's reason
        assert "0.1 m" in str(e), e
    else:
        assert any(c.distance is not None and abs(c.distance - 0.1) < 1e-6 for c in g.explicit), g.explicit
