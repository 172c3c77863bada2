"""The compiled chart (drake_dcg/language/chart.py) is nltk's left-corner chart, edge for edge.

The parser runs nltk's LeftCornerChartParser algorithm over integers and leaves out productions
no parse of the sentence can use. These tests build nltk's own chart for the same sentence and
check that every edge of a complete parse is in ours with the same child-pointer lists in the same
order (so k-best extraction, ties included, gives nltk's answer), that what we leave out is dead,
and that the parser's k-best equals k-best run over nltk's chart.
"""
from __future__ import annotations

import heapq
import random

import nltk
import pytest
from nltk.parse.chart import LeafEdge

from drake_dcg.language.chart import Chart, CompiledGrammar
from drake_dcg.language.normalize import NUMBER_TERMINAL, is_number
from drake_dcg.language.parser import MAX_TOKENS, _prepare, _to_items, grammar_tags, load_grammar, parse_scored
from drake_dcg.lexicon import load_lexicon

LEX = load_lexicon()

SENTENCES = [
    "go to the red box", "go to the box near the table and face the chair while avoiding the big cone near the sink",
    "go to the box " + " ".join(["near the red table"] * 9),
    "go to the red box near the table and face the chair while avoiding the cone and touch the ball "
    "that is behind the couch near the sink with your gripper without touching the big blue chair near the pipe",
    "go within 1 m of the yellow chair", "go to the red box, then touch it", "go to the left or the right of the table",
    "move near the red box and the blue crate", "go to the box near the table or the chair near the sink then face it",
    "touch the red box the blue crate and the green ball without touching the big chair near the red table",
]


def _terminals(sentence: str) -> list[str]:
    words, _ = _prepare(sentence, LEX)
    return [NUMBER_TERMINAL if is_number(t) else t for t in words]


def _nltk_chart(grammar, terminals):
    return nltk.parse.chart.LeftCornerChartParser(grammar.pcfg).chart_parse(terminals)


def _live(chart, n, start):
    """Complete edges of nltk's chart that some complete parse uses."""
    roots = [e for e in chart.select(start=0, end=n, lhs=start, is_complete=True)]
    live, stack = set(), list(roots)
    while stack:
        e = stack.pop()
        if e in live:
            continue
        live.add(e)
        for cpl in chart.child_pointer_lists(e):
            stack.extend(cpl)
    return live


def _key(e):
    if isinstance(e, LeafEdge):
        return ("leaf", e.start())
    return (e.lhs().symbol(), tuple(s if isinstance(s, str) else s.symbol() for s in e.rhs()), e.dot(), e.start(), e.end())


def _ours_key(chart: Chart, e: int):
    g = chart.grammar
    if chart.is_leaf(e):
        return ("leaf", chart.start[e])
    p = chart.prod[e]
    return (g.names[g.lhs[p]], tuple(g.names[s] for s in g.rhs[p]), chart.dot[e], chart.start[e], chart.end[e])


def _sentences():
    rng = random.Random(7)
    grammar = load_grammar(LEX)
    out = list(SENTENCES)

    def gen(sym, words, depth=0):
        if depth > 30 or len(words) > MAX_TOKENS:
            raise RecursionError
        prods = grammar.pcfg.productions(lhs=sym)
        for s in rng.choices(prods, weights=[p.prob() for p in prods])[0].rhs():
            if isinstance(s, str):
                words.append(s)
            else:
                gen(s, words, depth + 1)

    while len(out) < 40:
        words: list[str] = []
        try:
            gen(grammar.pcfg.start(), words)
        except RecursionError:
            continue
        if 8 <= len(words) <= MAX_TOKENS:
            sentence = " ".join("20" if w == "#num" else w for w in words)
            try:  # only what reaches the chart: scope and distance rules refuse some before parsing
                _prepare(sentence, LEX)
            except ValueError:
                continue
            out.append(sentence)
    return out


CASES = _sentences()


@pytest.mark.parametrize("sentence", CASES)
def test_live_edges_and_their_child_pointer_lists_are_nltks(sentence):
    terminals = _terminals(sentence)
    grammar = load_grammar(LEX)
    theirs = _nltk_chart(grammar, terminals)
    ours = Chart(grammar.chart, terminals)
    n = len(terminals)
    by_key = {_ours_key(ours, e): e for e in range(len(ours.prod))}
    assert len(by_key) == len(ours.prod)  # one edge per (production, dot, span)
    live = _live(theirs, n, grammar.pcfg.start())
    assert live, sentence
    for edge in live:
        mine = by_key.get(_key(edge))
        assert mine is not None, (sentence, edge)
        if isinstance(edge, LeafEdge):
            continue
        expected = [tuple(_key(c) for c in cpl) for cpl in theirs.child_pointer_lists(edge)]
        got = [tuple(_ours_key(ours, c) for c in cpl) for cpl in ours.child_pointer_lists(mine)]
        assert got == expected, (sentence, edge)
    roots = [_key(e) for e in theirs.select(start=0, end=n, lhs=grammar.pcfg.start(), is_complete=True)]
    assert [_ours_key(ours, e) for e in ours.roots("S")] == roots
    all_theirs = {_key(e) for e in theirs.edges()}
    assert set(by_key) <= all_theirs  # ours adds nothing nltk would not
    assert len(ours.prod) <= theirs.num_edges()


def _nltk_kbest(chart, grammar, k):
    """The parser's k-best search as it ran over nltk's chart before chart.py."""
    logprob = {(p.lhs(), p.rhs()): __import__("math").log(p.prob()) for p in grammar.pcfg.productions()}
    memo = {}

    def best(edge):
        if edge in memo:
            return memo[edge]
        if isinstance(edge, LeafEdge):
            out = [(0.0, (edge.lhs(), edge.start()))]
        else:
            rule = logprob[(edge.lhs(), edge.rhs())]
            cands = []
            for cpl in chart.child_pointer_lists(edge):
                combos = [(rule, ())]
                for child in cpl:
                    sub = best(child)
                    combos = heapq.nlargest(k, ((a + b, kids + (d,)) for a, kids in combos for b, d in sub),
                                            key=lambda x: x[0])
                cands.extend(combos)
            out = heapq.nlargest(k, ((lp, (edge.lhs(), kids)) for lp, kids in cands), key=lambda x: x[0])
        memo[edge] = out
        return out
    return best


@pytest.mark.parametrize("sentence", CASES[:20])
def test_k_best_over_our_chart_is_k_best_over_nltks(sentence):
    words, index = _prepare(sentence, LEX)
    terminals = [NUMBER_TERMINAL if is_number(t) else t for t in words]
    grammar = load_grammar(LEX)
    theirs = _nltk_chart(grammar, terminals)
    best = _nltk_kbest(theirs, grammar, 7)
    roots = list(theirs.select(start=0, end=len(terminals), lhs=grammar.pcfg.start(), is_complete=True))
    expected = heapq.nlargest(7, (d for r in roots for d in best(r)), key=lambda x: x[0])
    expected = [(lp, _to_items(node, grammar.tag_of, words, index)[0].bracketed()) for lp, node in expected]
    try:
        got = parse_scored(sentence, k=5, lexicon=LEX)
    except ValueError:  # refused after parsing (carrying): nltk's k-best must have nothing else either
        return
    # the parser keeps the first k distinct trees of those derivations (minus refused readings)
    distinct = []
    for lp, tree in expected:
        if tree not in [t for _, t in distinct]:
            distinct.append((lp, tree))
    kept = [(lp, p.bracketed()) for p, lp in got]
    assert all(item in distinct for item in kept)
    assert kept == [d for d in distinct if d in kept]  # same order, same log-probabilities to the bit


def test_a_word_no_production_covers_is_named_as_nltk_names_it():
    grammar = load_grammar(LEX)
    with pytest.raises(ValueError, match=r"Grammar does not cover some of the input words: \"'zzz'\""):
        Chart(grammar.chart, ["go", "zzz"])


def test_duplicate_productions_are_one_edge_with_the_last_probability():
    g = CompiledGrammar([("S", "A", 0.5), ("S", "A", 0.5), ("A", '"x"', 1.0)], start="S")
    assert len(g.lhs) == 2
    chart = Chart(g, ["x"])
    assert len(chart.roots("S")) == 1


def test_pruning_keeps_only_productions_a_sentence_can_use():
    g = CompiledGrammar([("S", "A", 0.5), ("S", "A B", 0.5), ("A", '"x"', 1.0), ("B", '"y"', 1.0),
                         ("C", "A", 1.0)], start="S")
    x, y = g.word_id["x"], g.word_id["y"]
    first = g.live_first([x])
    a = g.names.index("A")
    assert [g.rhs[p] for p in first[a]] == [(a,)]  # S -> A B needs a "y"; C is unreachable
    assert len(g.live_first([x, y])[a]) == 2
    assert Chart(g, ["x", "y"]).roots("S") and Chart(g, ["x"]).roots("S")


def test_a_grammar_with_words_inside_its_rules_is_charted_as_nltk_charts_it():
    """Terminals after the first symbol of a rule (the shipped grammar has none yet) go through
    the filter's word branch and the leaves' index; ambiguity gives several child-pointer lists."""
    rules = [("S", "NP", 0.3), ("S", "S \"and\" S", 0.3), ("S", "NP \"of\" NP", 0.4),
             ("NP", '"x"', 0.5), ("NP", "NP NP", 0.5)]
    text = "\n".join(f"{lhs} -> {rhs} [{p}]" for lhs, rhs, p in rules)
    pcfg = nltk.PCFG.fromstring(text)
    g = CompiledGrammar(rules, start="S")
    for words in (["x"], ["x", "x", "x"], ["x", "of", "x", "and", "x", "x"], ["x", "and", "x", "and", "x"]):
        theirs = nltk.parse.chart.LeftCornerChartParser(pcfg).chart_parse(words)
        ours = Chart(g, words)
        by_key = {_ours_key(ours, e): e for e in range(len(ours.prod))}
        for edge in _live(theirs, len(words), pcfg.start()):
            mine = by_key[_key(edge)]
            if not isinstance(edge, LeafEdge):
                assert [tuple(_key(c) for c in cpl) for cpl in theirs.child_pointer_lists(edge)] == \
                    [tuple(_ours_key(ours, c) for c in cpl) for cpl in ours.child_pointer_lists(mine)]
        assert [_ours_key(ours, e) for e in ours.roots("S")] == \
            [_key(e) for e in theirs.select(start=0, end=len(words), lhs=pcfg.start(), is_complete=True)]


def test_the_chart_times_out():
    grammar = load_grammar(LEX)
    with pytest.raises(TimeoutError):
        Chart(grammar.chart, _terminals("go to the box " + " ".join(["near the red table"] * 9)), max_time=0.0)


def test_grammar_tags_are_the_tags_of_the_words_lexical_rules():
    grammar = load_grammar(LEX)
    for word in ("go", "box", "the", "near", "red", "closer", "then", "#num", "notaword"):
        expected = {grammar.tag_of.get(p.lhs().symbol(), "") for p in grammar.pcfg.productions()
                    if p.is_lexical() and p.rhs() == (word,)}
        assert grammar_tags(word, grammar) == expected, word
