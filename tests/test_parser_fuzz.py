"""Random input never crashes the parser or makes it slow: trees, or an InstructionError, in bounded time."""
from __future__ import annotations

import random
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drake_dcg.language.errors import InstructionError, OutOfScopeError, TooLongError
from drake_dcg.language.parser import MAX_TOKENS, _to_items, load_grammar, parse
from drake_dcg.language.phrase import Phrase
from drake_dcg.language.scope import out_of_scope_reading
from drake_dcg.lexicon import load_lexicon

LEX = load_lexicon()
WORDS = sorted(LEX.all_words())
FRAGMENTS = ["go to", "the box", "near the table", "and", "the red chair", "while avoiding", "the cone",
             "approach", "with your gripper", "that is behind", "the sink", "touch", "to the left of",
             "the biggest ball", "without touching", "in front of", "your hand", "keep clear of", "put",
             # people's phrasings (docs/language.md): address, particles, conjoined PPs, purpose verbs
             "robot", "go back to", "flee from", "and to", "right next to", "turn to face", "go and",
             "avoiding", "that's near"]
# A bound against blow-ups (an exponential chart), not a speed target: `drake-dcg bench parse`
# measures typical times of a few ms. The grammar is loaded once first, so no call pays for it,
# and the bound is wide enough for a loaded two-core machine.
parse("go to the box")
BOUND_S = 10.0
SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True, database=None)


def _check(instruction: str) -> list[Phrase] | None:
    start = time.perf_counter()
    try:
        trees = parse(instruction)
    except InstructionError:
        trees = None
    assert time.perf_counter() - start < BOUND_S, instruction
    if trees is not None:
        assert 1 <= len(trees) <= 5
        for t in trees:
            # SPEC 8.4: an opening NP may introduce a referent ("see the cone? go touch it")
            assert t.label == "S" and [c.label for c in t.children] in (["VP"], ["NP", "VP"])
            assert t.bracketed().startswith("(S (")
    return trees


@settings(max_examples=200, **SETTINGS)
@given(st.lists(st.sampled_from(WORDS), min_size=0, max_size=45))
def test_random_lexicon_words(words):
    _check(" ".join(words))


@settings(max_examples=100, **SETTINGS)
@given(st.lists(st.sampled_from(FRAGMENTS), min_size=1, max_size=22))
def test_random_fragments_up_to_and_past_the_length_limit(fragments):
    _check(" ".join(fragments))


@settings(max_examples=100, **SETTINGS)
@given(st.text(max_size=300))
def test_random_characters(text):
    _check(text)


def test_very_long_input_is_rejected_quickly():
    start = time.perf_counter()
    for text in ("go to the box " * 20000, "x" * 100000, "the " * 41):
        try:
            parse(text)
        except (TooLongError, InstructionError):
            pass
    assert time.perf_counter() - start < 10.0


def _generate(rng: random.Random, grammar, symbol, words: list[str], depth: int = 0):
    """A random derivation from the PCFG, in the parser's (symbol, children) form; leaves (word, position)."""
    if depth > 30 or len(words) > MAX_TOKENS:
        raise RecursionError
    prods = grammar.pcfg.productions(lhs=symbol)
    prod = rng.choices(prods, weights=[p.prob() for p in prods])[0]
    kids = []
    for s in prod.rhs():
        if isinstance(s, str):
            words.append(s)
            kids.append((s, len(words) - 1))
        else:
            kids.append(_generate(rng, grammar, s, words, depth + 1))
    return (symbol, tuple(kids))


@settings(max_examples=150, **SETTINGS)
@given(st.integers(min_value=0, max_value=2**32))
def test_every_sentence_of_the_grammar_parses_back_to_its_tree(seed):
    grammar = load_grammar(LEX)
    rng = random.Random(seed)
    while True:
        words: list[str] = []
        try:
            derivation = _generate(rng, grammar, grammar.pcfg.start(), words)
        except RecursionError:
            continue
        if len(words) <= MAX_TOKENS:
            break
    words = ["20" if x == "#num" else x for x in words]  # the number terminal stands for any number (SPEC 8.1)
    (tree,) = _to_items(derivation, grammar.tag_of, words, list(range(len(words))))
    try:
        trees = parse(" ".join(words), k=50)
    except OutOfScopeError as e:  # "turn near the box", "face back to the box": turning without a landmark
        if e.what == "negated commands":  # SPEC 8.4: only go / approach / touch verbs may be negated
            assert e.phrase in ("don't", "do not", "never", "not"), (words, e.phrase)
            return
        if e.what == "picking up or carrying objects":  # a put verb with a scene object (language/scope.py)
            assert LEX.verb_meaning(e.phrase.split()[0]) == "put", (words, e.phrase)
            return
        if e.what == "moving or stopping objects":  # "get a fridge", "roll the barrel": a go verb with an object
            assert LEX.verb_meaning(e.phrase.split()[0]) == "go", (words, e.phrase)
            return
        # ... and "turn near the box": turning without a landmark
        assert LEX.verb_base(e.phrase.split()[0]) in ("turn", "face", "look", "wait", "stop"), (words, e.phrase)
        return
    if len(trees) < 50 and out_of_scope_reading(tree, LEX) is None:  # scope.py drops the readings that move objects
        assert tree.bracketed() in [t.bracketed() for t in trees]
