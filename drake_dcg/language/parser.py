"""Instructions to Phrase trees: tokenise, check scope and words, chart-parse, k-best.

The grammar (`grammar.pcfg`) is a PCFG over word classes; its lexical rules
are generated here from the `Lexicon`, so a word a user adds to the lexicon is
parsed without touching the grammar. Parsing uses nltk's left-corner chart
algorithm, compiled over integers (chart.py: the same packed chart as nltk's
LeftCornerChartParser, polynomial in the sentence length, without importing
nltk), and extracts the k most
probable derivations from it with an exact k-best search over the chart, so
an ambiguous sentence ("go to the box near the table") never enumerates all
its trees. Helper symbols of the grammar are flattened away: the result
follows docs/language.md (the tree contract with the grounding model).
"""
from __future__ import annotations

import functools
import heapq
import math
import re
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from drake_dcg.language.chart import Chart, CompiledGrammar
from drake_dcg.language.errors import (
    DistanceError,
    EmptyInstructionError,
    OutOfScopeError,
    TooLongError,
    UnknownWordError,
    UnparseableError,
)
from drake_dcg.language.phrase import Phrase, Token
from drake_dcg.language.scope import carrying_in_words, out_of_scope_reading
from drake_dcg.language.bearing import lexical_rules as bearing_rules
from drake_dcg.language.distance import lexical_rules as distance_rules
from drake_dcg.language.normalize import (NUMBER_TERMINAL, check_numbers, drop_courtesy, is_comma_number,
                                          is_goal_free, is_number,
                                         read_numbers)
from drake_dcg.language.tokenize import tokenize
from drake_dcg.lexicon import Lexicon, LexiconError, load_lexicon

if TYPE_CHECKING:  # nltk is imported only where it is used (its package import takes most of a second)
    import nltk

__all__ = ["parse", "parse_scored", "tokenize", "load_grammar", "Grammar", "MAX_TOKENS"]

MAX_TOKENS = 40
GRAMMAR_PATH = Path(__file__).with_name("grammar.pcfg")
PHRASE_LABELS = frozenset({"S", "VP", "NP", "PP", "SBAR"})
# Seconds the chart may take before the parse is abandoned (bounds pathological inputs).
CHART_TIME_LIMIT = 5.0
# Seconds the search for a "did you mean" sentence may take (at most 12 parses; the cap only
# bounds pathological inputs, so the suggestion does not depend on the machine's load).
NEARBY_TIME_LIMIT = 1.0
_START = "S"


# --------------------------------------------------------------------------- grammar


@dataclass(frozen=True)
class Grammar:
    """The PCFG for one lexicon, with what the tree conversion and k-best search need.

    `chart` is the grammar compiled for the packed chart parser (chart.py, nltk's left-corner
    algorithm over integers); `pcfg`, nltk's reading of the same text, is built on first use
    (the diagnosis of an unparseable instruction, inspection, tests)."""

    chart: CompiledGrammar
    tag_of: dict[str, str]  # pre-terminal symbol -> Penn tag
    logprob: tuple[float, ...]  # production of `chart` -> log P(rule)
    text: str  # the full grammar, lexical rules included (for inspection)

    @functools.cached_property
    def pcfg(self) -> "nltk.PCFG":
        import nltk

        return nltk.PCFG.fromstring(self.text)

    @functools.cached_property
    def parser(self) -> "nltk.ChartParser":
        """nltk's own left-corner parser for this grammar (what `chart` compiles; for comparison)."""
        import nltk

        return nltk.parse.chart.LeftCornerChartParser(self.pcfg, max_time=CHART_TIME_LIMIT)

    def earley(self) -> "nltk.parse.EarleyChartParser":
        import nltk

        return nltk.parse.EarleyChartParser(self.pcfg)


def _read_weighted(text: str) -> list[tuple[str, str, float]]:
    """(lhs, rhs, weight) of each alternative in the grammar file (continuation lines start with '|')."""
    rules: list[tuple[str, str, float]] = []
    lhs = None
    for n, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        if "->" in line:
            lhs, line = (s.strip() for s in line.split("->", 1))
        elif not line.startswith("|") or lhs is None:
            raise ValueError(f"{GRAMMAR_PATH.name}:{n}: expected 'LHS -> ...' or a '|' continuation")
        for alt in filter(None, (a.strip() for a in line.split("|"))):
            m = re.fullmatch(r"(.*?)\s*\[([0-9.eE+-]+)\]", alt)
            if not m:
                raise ValueError(f"{GRAMMAR_PATH.name}:{n}: alternative '{alt}' has no [weight]")
            rules.append((lhs, m.group(1), float(m.group(2))))
    return rules


def _quote(word: str) -> str:
    if '"' in word:
        raise ValueError(f"lexicon word {word!r} cannot contain a double quote")
    return f'"{word}"'


def _lexical_rules(lex: Lexicon) -> tuple[list[tuple[str, str, float]], dict[str, str]]:
    """Rules from each word class of the grammar to generated pre-terminals, and their tags."""
    rules: list[tuple[str, str, float]] = []
    tag_of: dict[str, str] = {}

    def role(name: str, words_tags: dict[str, str]) -> None:
        by_tag: dict[str, list[str]] = {}
        for w, t in words_tags.items():
            by_tag.setdefault(t, []).append(w)
        if not by_tag:  # keep the grammar well formed for a lexicon without this class
            return
        for t, words in sorted(by_tag.items()):
            pre = f"t{name.lower()}_{re.sub(r'[^A-Za-z0-9]', 'S', t)}"
            tag_of[pre] = t
            rules.append((name, pre, float(len(words))))
            rules.extend((pre, _quote(w), 1.0) for w in words)

    role("_OBJS", {w: "NNS" for w in lex.plurals()})  # SPEC 8.4 plurals
    role("_COUNT", {w: "CD" for w in lex.counts()})
    role("_MOTION", {str(w).lower(): "JJ" for w in (lex.raw.get("motion_adjectives") or {})})
    objects = {w: "NN" for t in lex.types.values() for w in t.words}
    objects.update({w: "NN" for w in lex.any_type})
    parts = lex.robot_parts()
    role("_DET", lex.function_words("determiners"))
    role("_OBJ", objects)
    role("_PART", {w: "NN" for w in parts if lex.robot_part_tag(w) == "NN"})
    role("_SELF", {w: "PRP" for w in parts if lex.robot_part_tag(w) == "PRP"})
    role("_COLOR", {w: "JJ" for w in lex.colors})
    sizes = lex.size_adjectives()
    for name, degree in (("_SIZE", "positive"), ("_CMP", "comparative"), ("_SUP", "superlative")):
        role(name, {w: a.tag for w, a in sizes.items() if a.degree == degree})
    role("_VB", {w: "VB" for w in lex.verb_heads()})
    role("_VBG", {lex.ing_form(w): "VBG" for w in lex.verb_heads()})
    # verbs of one meaning, for constructions only they take ("go back to X", "flee from X")
    role("_VBGO", {w: "VB" for w in lex.verbs("go")})
    role("_VBLV", {w: "VB" for w in lex.verbs("leave")})
    for name, section in (("_WITH", "instrument_prepositions"), ("_SUB", "subordinators"),
                          ("_AND", "conjunctions"), ("_REL", "relative_pronouns"), ("_IS", "copulas"),
                          ("_POS", "possessives"), ("_PRT", "verb_particles"), ("_FROM", "source_prepositions"),
                          ("_INF", "infinitive_markers"), ("_INT", "intensifiers"), ("_PRON", "pronouns"),
                          ("_DOAUX", "negation_auxiliaries"), ("_NOTP", "negation_particles"),
                          ("_PRTO", "serial_particles"), ("_OF", "partitives"),
                          ("_ONE", "one_nouns"), ("_TPRT", "touch_particles")):
        role(name, lex.function_words(section))
    word_pre: dict[tuple[str, str], str] = {}
    for prep in lex.prepositions():
        seq = []
        for w, t in zip(prep.words, prep.tags):
            if (w, t) not in word_pre:
                pre = f"tp{len(word_pre)}"
                word_pre[(w, t)] = pre
                tag_of[pre] = t
                rules.append((pre, _quote(w), 1.0))
            seq.append(word_pre[(w, t)])
        rules.append(("_PHEAD", " ".join(seq), 1.0))
    rules.extend(_structure_rules(lex, word_pre, tag_of))
    for more in (distance_rules, bearing_rules):  # SPEC 8.1 distances, 8.4 bearings and superlatives
        extra, extra_tags = more(lex, _quote)
        rules += extra
        tag_of.update(extra_tags)
    return rules, tag_of


# Schema 2 (SPEC 8.2, 8.3): grammar roles of the stage and alternative words (lexicon
# STRUCTURE_SECTIONS), multi-word entries as flat token sequences like prepositions.
_STRUCTURE_ROLES = {"_THEN": "stage_adverbs", "_NEXT": "stage_next", "_FIRST": "stage_first",
                    "_AFTER": "stage_after", "_BEFORE": "stage_before", "_YOU": "subject_pronouns",
                    "_OR": "disjunctions", "_EITHER": "either_words", "_EXCEPT": "exception_words",
                    "_INDIFF": "indifference"}  # "_ONE" ("the small one") is a role of its own (one_nouns)


def _structure_rules(lex: Lexicon, word_pre: dict[tuple[str, str], str],
                     tag_of: dict[str, str]) -> list[tuple[str, str, float]]:
    """Lexical rules of the stage/alternative roles, and the split place heads of "the left or
    the right of X": _PHEADL is a preposition ending in "of" without it ("to the left"), _PHEADR
    such a preposition or its tail from the side word on ("right of")."""
    rules: list[tuple[str, str, float]] = []

    def pre(w: str, t: str) -> str:
        if (w, t) not in word_pre:
            word_pre[(w, t)] = f"tp{len(word_pre)}"
            tag_of[word_pre[(w, t)]] = t
            rules.append((word_pre[(w, t)], _quote(w), 1.0))
        return word_pre[(w, t)]

    for role, section in _STRUCTURE_ROLES.items():
        for phrase, tags in lex.function_words(section).items():
            rules.append((role, " ".join(pre(w, t) for w, t in zip(phrase.split(), tags.split())), 1.0))
    left, right = set(), set()
    for prep in lex.prepositions():
        if len(prep.words) >= 2 and prep.words[-1] == "of":
            seq = [pre(w, t) for w, t in zip(prep.words, prep.tags)]
            left.add(" ".join(seq[:-1]))
            for i in range(len(seq) - 1):
                right.add(" ".join(seq[i:]))
    rules.extend(("_PHEADL", rhs, 1.0) for rhs in sorted(left))
    rules.extend(("_PHEADR", rhs, 1.0) for rhs in sorted(right))
    return rules


def _normalised(rules: list[tuple[str, str, float]]) -> tuple[list[tuple[str, str, float]], str]:
    """The rules with their weights normalised per left-hand side, and the grammar text nltk reads.

    Each probability is the number the text holds (nltk's reading of it), so the compiled
    chart and nltk's PCFG agree to the last bit."""
    totals: dict[str, float] = {}
    for lhs, _, w in rules:
        totals[lhs] = totals.get(lhs, 0.0) + w
    # positional notation: nltk reads no exponent ("1e-05")
    probs = [f"{w / totals[lhs]:.17f}" for lhs, _, w in rules]
    text = "\n".join(f"{lhs} -> {rhs} [{p}]" for (lhs, rhs, _), p in zip(rules, probs))
    return [(lhs, rhs, float(p)) for (lhs, rhs, _), p in zip(rules, probs)], text


@functools.lru_cache(maxsize=1)
def _grammar_rules() -> tuple[tuple[str, str, float], ...]:
    return tuple(_read_weighted(GRAMMAR_PATH.read_text(encoding="utf-8")))


_CACHE: dict[str, Grammar] = {}
_CACHE_LOCK = threading.Lock()


def load_grammar(lexicon: Lexicon | None = None) -> Grammar:
    """The grammar and parser for `lexicon` (the default lexicon if None), built once per lexicon
    and kept in derived_cache beside the shipped model (keyed by the lexicon, grammar.pcfg and
    the code that builds it), so a new process reads it instead of building it."""
    lex = lexicon or load_lexicon()
    key = lex.digest()
    with _CACHE_LOCK:
        cached = _CACHE.get(key)
    if cached is not None:
        return cached
    from drake_dcg import derived_cache
    from drake_dcg.resources import default_model_dir

    grammar = derived_cache.cached("grammar", _stored_key(lex), lambda: _build_grammar(lex), encode=_grammar_tables,
                                   decode=_grammar_from_tables, beside=default_model_dir())
    with _CACHE_LOCK:
        if len(_CACHE) > 16:
            _CACHE.clear()
        _CACHE.setdefault(key, grammar)
    return grammar


def _stored_key(lex: Lexicon) -> str:
    """The lexicon's mapping in its own order (the order of its words is the order of the grammar's
    rules, so two orders are two entries), grammar.pcfg and the code that compiles them."""
    import json

    from drake_dcg import derived_cache

    return derived_cache.digest(json.dumps(lex.raw, default=str), GRAMMAR_PATH.read_bytes(), _code_digest())


@functools.lru_cache(maxsize=1)
def _code_digest() -> str:
    """The source of everything that turns a lexicon into the grammar: this package's modules
    (lexical rules, distances, bearings, the chart's indexes), the lexicon's accessors, symbols."""
    from drake_dcg import derived_cache, lexicon as lexicon_module, symbols

    here = Path(__file__).parent
    return derived_cache.source_digest([*sorted(here.glob("*.py")), lexicon_module, symbols])


def _grammar_tables(g: Grammar) -> dict:
    return {"chart": g.chart.tables(), "tag_of": g.tag_of, "text": g.text}


def _grammar_from_tables(t: dict) -> Grammar:
    compiled = CompiledGrammar.from_tables(t["chart"])
    tag_of = {str(k): str(v) for k, v in t["tag_of"].items()}
    return Grammar(chart=compiled, tag_of=tag_of, logprob=tuple(math.log(p) for p in compiled.prob), text=str(t["text"]))


def _build_grammar(lex: Lexicon) -> Grammar:
    """The grammar of `lex` built from grammar.pcfg and the lexicon's word classes."""
    lexical, tag_of = _lexical_rules(lex)
    rules = list(_grammar_rules()) + lexical
    defined = {lhs for lhs, _, _ in rules}
    used = {s for _, rhs, _ in rules for s in rhs.split() if not s.startswith('"')}
    # A word class the lexicon leaves empty (a user file without possessives, say) drops the
    # rules that need it, so the grammar stays consistent.
    missing = used - defined
    while missing:
        rules = [r for r in rules if not (set(r[1].split()) & missing)]
        defined = {lhs for lhs, _, _ in rules}
        used = {s for _, rhs, _ in rules for s in rhs.split() if not s.startswith('"')}
        missing = used - defined
    if "S" not in defined:
        raise LexiconError(f"{', '.join(lex.sources)}: the lexicon has no verbs or prepositions, "
                           f"so no instruction can be parsed with it")
    normalised, text = _normalised(rules)
    compiled = CompiledGrammar(normalised, start=_START)
    logprob = tuple(math.log(p) for p in compiled.prob)
    return Grammar(chart=compiled, tag_of=tag_of, logprob=logprob, text=text)


# --------------------------------------------------------------------------- checks


def _scope_hits(tokens: list[str], lex: Lexicon) -> tuple[OutOfScopeError | None, frozenset[int]]:
    """The earliest out-of-scope phrase (as an error, not raised) and the positions of every
    out-of-scope phrase's words: those are named as out of scope, never as unknown words."""
    by_first = _scope_index(lex)
    first: OutOfScopeError | None = None
    covered: set[int] = set()
    for i, tok in enumerate(tokens):
        for phrase, rule in by_first.get(tok, ()):
            n = len(phrase)
            if tuple(tokens[i:i + n]) != phrase:
                continue
            if any(tokens[i + n:i + n + len(after)] == after for after in _after_words(rule)):
                continue
            if rule.unless_followed_by and _distance_follows(tokens, i + n, lex):
                continue  # "move back 2 m from the box", "go back about a metre from X": a place follows
            covered.update(range(i, i + n))
            if first is None:
                text = _shown(list(phrase))  # "don't", not "do n't"
                first = OutOfScopeError(text, i, rule.what, rule.say)
            break
    return first, frozenset(covered)


_SCOPE_CACHE: dict[str, dict] = {}


def _distance_follows(tokens: list[str], k: int, lex: Lexicon) -> bool:
    """A stated distance (SPEC 8.1) starts at token k: a number, or a qualifier ("about", "at least")."""
    if k >= len(tokens):
        return False
    if re.fullmatch(r"\d+(\.\d+)?[a-z]*|#num", tokens[k]):
        return True
    w = lex.wording()
    for words in w.numbers:  # "a metre", "two metres", "half a metre"
        n = len(words)
        if tuple(tokens[k:k + n]) == words and k + n < len(tokens) and tokens[k + n] in w.units:
            return True
    # a qualifier counts only before a number: "turn around" is no distance ("around 2 m" is)
    return any(tuple(tokens[k:k + len(q)]) == q and _distance_follows(tokens, k + len(q), lex)
               for q in lex.wording().qualifiers)


@functools.lru_cache(maxsize=256)
def _after_words(rule) -> tuple[list[str], ...]:
    """The word sequences (one word or several: "the robot") that put a rule's phrase back in scope."""
    return tuple(after.split() for after in rule.unless_followed_by)


def _scope_index(lex: Lexicon) -> dict:
    """Out-of-scope phrases by first word; at one position the first rule listed wins, then the longest phrase."""
    key = lex.digest()
    index = _SCOPE_CACHE.get(key)
    if index is None:
        index = {}
        for rank, rule in enumerate(lex.out_of_scope_rules()):
            for phrase in rule.phrases:
                index.setdefault(phrase[0], []).append((rank, -len(phrase), phrase, rule))
        index = {w: [(p, r) for _, _, p, r in sorted(v, key=lambda x: x[:2])] for w, v in index.items()}
        _SCOPE_CACHE[key] = index
    return index


def _suggest(word: str, lex: Lexicon) -> str | None:
    """The lexicon word closest in spelling, only within SPEC 8.4's one or two edits (one for
    words of five letters or fewer, so "could" is not taken for "hold", nor "on" for "join").
    A chat spelling the lexicon lists ("ur", "thx") is answered with the words it stands for."""
    meant = lex.spelling_suggestion(word)
    if meant is not None:
        return meant
    from nltk.metrics.distance import edit_distance  # only for an unknown word: nltk loads slowly

    allowed = 1 if len(word) <= 5 else 2
    best: tuple[int, str] | None = None
    for cand in sorted(lex.all_words()):
        if abs(len(cand) - len(word)) > allowed or not cand.isalpha() or len(cand) < 2:
            continue
        d = edit_distance(word, cand, transpositions=True)
        if d <= allowed and (best is None or d < best[0]):
            best = (d, cand)
    return best[1] if best else None


def _shown(tokens: list[str]) -> str:
    """The tokens as one text with clitics joined back ("don't", not "do n't")."""
    return re.sub(r" (n't|'\w+)\b", r"\1", " ".join(tokens))


def _prepare(instruction: str, lex: Lexicon) -> tuple[list[str], list[int]]:
    """Tokens to parse and their positions in `tokenize(instruction)`, after every input check."""
    if not isinstance(instruction, str):
        raise EmptyInstructionError(f"the instruction must be text, got {type(instruction).__name__}")
    tokens = tokenize(instruction)
    if not tokens:
        raise EmptyInstructionError()
    if len(tokens) > 4 * MAX_TOKENS:  # far too long whatever courtesy is dropped: do not normalise it
        raise TooLongError(len(tokens), MAX_TOKENS)
    out_of_scope, covered = _scope_hits(tokens, lex)
    ignored = lex.ignored_words()
    # courtesy dropped, numbers and units read (normalize.py), checked below
    pairs = read_numbers(drop_courtesy(list(enumerate(tokens)), lex), lex)
    kept = [(i, t) for i, t in pairs if t not in ignored]
    # SPEC 8.4: every unknown word is named at once, before any other complaint (an out-of-scope
    # phrase or a bad distance elsewhere in the sentence is added to the message)
    unknown = [(t, i, _suggest(t, lex)) for i, t in kept
               if not lex.is_known(t) and not is_number(t) and not is_comma_number(t) and i not in covered
               and not is_goal_free(t, lex)]  # skipped inside the chart at a cost (SPEC 9.4), never unknown
    if unknown:
        also = ""
        if out_of_scope is not None:
            also = str(out_of_scope)
        else:
            try:
                check_numbers(pairs, lex)
            except DistanceError as e:
                also = str(e)
        raise UnknownWordError(*unknown[0], _shown(tokens), tuple(unknown[1:]), also=also)
    if out_of_scope is not None:
        raise out_of_scope
    check_numbers(pairs, lex)  # SPEC 8.1: a unit, and inside [0.05, 20] m (DistanceError)
    # "robot, go to the box" / "go to the box, robot": an address before a verb or at the end
    # (not after a determiner: "move the robot") is dropped, its slot kept
    vocatives = lex.vocatives()
    if len(kept) > 1 and kept[0][1] in vocatives and "VB" in lex.tags(kept[1][1]):
        kept = kept[1:]
    if len(kept) > 2 and kept[-1][1] in vocatives and not {"DT", "PRP$", "POS"} & set(lex.tags(kept[-2][1])):
        kept = kept[:-1]
    if not kept:
        raise EmptyInstructionError(f'"{instruction.strip()}" gives no goal: say what the robot should do, '
                                    f'e.g. "go to the red box"')
    if len(kept) > MAX_TOKENS:
        raise TooLongError(len(kept), MAX_TOKENS)
    return [t for _, t in kept], [i for i, _ in kept]


# --------------------------------------------------------------------------- k-best


class _KBest:
    """Exact k-best derivations over a packed chart (each edge keeps its k best sub-derivations).

    A derivation is (symbol, children), a leaf (word, position). Lists are kept best first and
    ties in the order the chart found them (heapq.nlargest is stable), so the answer is the one
    nltk's chart gave; a merge that cannot reorder anything (one side a single derivation) is
    done without sorting."""

    def __init__(self, chart: Chart, logprob: tuple[float, ...], k: int):
        self.chart, self.logprob, self.k = chart, logprob, k
        self.memo: dict[int, list[tuple[float, tuple]]] = {}
        g = chart.grammar
        self.names = g.names

    def best(self, edge: int) -> list[tuple[float, tuple]]:
        got = self.memo.get(edge)
        if got is not None:
            return got
        chart, k = self.chart, self.k
        p = chart.prod[edge]
        if p < 0:  # a leaf: its word, and what skipping the goal-free words it spans costs
            pos = chart.leaf_pos[edge]
            out = [(chart.leaf_cost[edge], (chart.tokens[pos], pos))]
        else:
            rule = self.logprob[p]
            cands: list[tuple[float, tuple]] = []
            for cpl in chart.cpls[edge]:
                combos: list[tuple[float, tuple]] = [(rule, ())]
                for child in cpl:
                    sub = self.best(child)
                    if len(combos) == 1:  # both lists are best first: the sums are too
                        a, kids = combos[0]
                        combos = [(a + b, kids + (d,)) for b, d in sub]
                    elif len(sub) == 1:
                        b, d = sub[0]
                        combos = [(a + b, kids + (d,)) for a, kids in combos]
                    else:
                        combos = heapq.nlargest(k, ((a + b, kids + (d,)) for a, kids in combos for b, d in sub),
                                                key=_first)
                cands.extend(combos)
            name = self.names[chart.sym[edge]]
            if len(chart.cpls[edge]) > 1:
                cands = heapq.nlargest(k, cands, key=_first)
            out = [(lp, (name, kids)) for lp, kids in cands]
        self.memo[edge] = out
        return out


def _first(x: tuple) -> float:
    return x[0]


def _to_items(node, tag_of: dict[str, str], words: list[str], index: list[int], memo: dict | None = None) -> list:
    """Tokens and Phrases a derivation node contributes to its parent (helpers flattened).

    `memo` (id of a node -> its items, for nodes kept alive by the caller): the k best
    derivations share most of their sub-derivations, each converted once (phrases are immutable)."""
    if memo is not None:
        got = memo.get(id(node))
        if got is not None:
            return got
    sym, kids = node
    name = sym if isinstance(sym, str) else sym.symbol()  # a chart derivation, or one built from nltk's PCFG
    if name in tag_of:  # pre-terminal over one leaf
        _, pos = kids[0]
        return [Token(words[pos], tag_of[name], index[pos])]
    items: list = []
    for kid in kids:
        items.extend(_to_items(kid, tag_of, words, index, memo))
    if name.startswith("_"):
        if memo is not None:
            memo[id(node)] = items
        return items
    label = name.split("_", 1)[0]
    if label not in PHRASE_LABELS:
        raise AssertionError(f"grammar symbol {name} is neither a phrase, a helper nor a pre-terminal")
    tokens, children, order = [], [], []
    for it in items:
        if isinstance(it, Token):
            order.append(("t", len(tokens)))
            tokens.append(it)
        else:
            order.append(("c", len(children)))
            children.append(it)
    default = tuple([("t", i) for i in range(len(tokens))] + [("c", i) for i in range(len(children))])
    out = [Phrase(label, tuple(tokens), tuple(children), () if tuple(order) == default else tuple(order))]
    if memo is not None:
        memo[id(node)] = out
    return out


# --------------------------------------------------------------------------- diagnosis


def _diagnose(terminals: list[str], index: list[int], grammar: Grammar,
              shown: list[str] | None = None, lex: Lexicon | None = None) -> UnparseableError:
    """Say where the parse fails and what to type instead: the first token no instruction can
    continue with (or that the words end too early), the longest whole prefix, and then the first
    of: an accepted sentence one edit away (`_nearby`), the lexicon's usage hint for the word
    (`usage_hints`), or the words that can come at that point (`_expected`).

    The grammar reads `terminals` (every number one terminal); messages quote `shown`, the words as typed."""
    words = list(shown) if shown is not None else terminals
    text = _shown(words)
    try:
        from nltk.grammar import Nonterminal  # only to explain a failure: nltk loads slowly
        from nltk.parse.chart import LeafEdge

        chart = grammar.earley().chart_parse(terminals)
        reach = max((e.end() for e in chart.edges() if not isinstance(e, LeafEdge) and e.length() > 0),
                    default=0)
        complete = [e.end() for e in chart.edges()
                    if e.start() == 0 and e.is_complete() and e.lhs() == Nonterminal(_START)]
    except TimeoutError:
        return UnparseableError(f'"{text}" is not an instruction the grammar accepts (diagnosis timed out)')
    prefix = _shown(words[:max(complete)]) if complete else ""
    done = f'; "{prefix}" alone would be one' if prefix else ""
    expected = _expected(chart, reach, grammar)
    nearby = _nearby(terminals, words, reach, expected, grammar)
    if nearby == prefix:  # already said: "... alone would be one"
        nearby = None
    fix = f'; did you mean "{nearby}"?' if nearby else ""
    if reach < len(words):
        pos = index[reach]
        before = _shown(words[:reach])
        # the lexicon's advice for the word that cannot follow, else for the one before it
        # ("the left chair": "left" names a side)
        hint = _usage_hint(words[reach], lex) or (_usage_hint(words[reach - 1], lex, True) if reach else "")
        if hint:  # the lexicon's own advice for this word comes first
            fix = f"; {hint}"
        elif not fix:
            fix = _can_follow(before, expected, grammar)
        if before:
            msg = (f'"{text}" is not an instruction the grammar accepts: "{words[reach]}" (word {pos + 1}) '
                   f'cannot follow "{before}"{done}{fix}')
        else:
            msg = (f'"{text}" is not an instruction the grammar accepts: it cannot start with "{words[0]}"; '
                   f'begin with a verb, e.g. "go to the red box"' + (f"; {hint}" if hint else ""))
        return UnparseableError(msg, pos, prefix, nearby)
    verbless = "" if any(t in ("VB", "VBG") for w in words for t in grammar_tags(w, grammar)) else \
        '; begin with a verb, e.g. "go to the red box"'
    if not fix and not verbless:
        fix = _can_follow(text, expected, grammar)
    return UnparseableError(f'"{text}" is not an instruction the grammar accepts: it ends too early '
                            f'(after "{words[-1]}" something is missing){done}{verbless}{fix}', None, prefix, nearby)


# Tags of open word classes, described rather than listed when they may come next.
_OPEN_CLASSES = (("NN", "an object name"), ("NNS", "an object name"), ("JJ", "a describing word"),
                 ("JJR", "a describing word"), ("JJS", "a describing word"), ("CD", "a number"),
                 ("VB", "a verb"), ("VBG", "a verb"))
# Words `_nearby` may insert: determiners and prepositions ("go over to X", "go to the X").
_JOINING_TAGS = frozenset({"DT", "TO", "IN"})
# Closed-class words shown first when they may come next (the commonest ways on).
_FIRST_SHOWN = ("the", "to", "a", "near", "from", "of", "your", "m")


_PER_GRAMMAR: dict[tuple[str, int], tuple[Grammar, object]] = {}


def _per_grammar(fn):
    """Cache fn(grammar) while that grammar object lives (grammars hold dicts: not hashable)."""
    @functools.wraps(fn)
    def cached(grammar: Grammar):
        key = (fn.__name__, id(grammar))
        hit = _PER_GRAMMAR.get(key)
        if hit is None or hit[0] is not grammar:
            if len(_PER_GRAMMAR) > 32:
                _PER_GRAMMAR.clear()
            hit = _PER_GRAMMAR[key] = (grammar, fn(grammar))
        return hit[1]
    return cached


@_per_grammar
def _first_terminals(grammar: Grammar) -> dict:
    """Each grammar symbol -> the terminals a phrase of it can start with (the grammar has no empty rules)."""
    starts: dict = {}
    for prod in grammar.pcfg.productions():
        if prod.rhs():
            starts.setdefault(prod.lhs(), set()).add(prod.rhs()[0])
    first: dict = {}
    from nltk.grammar import Nonterminal

    def of(sym, seen=()) -> frozenset:
        if not isinstance(sym, Nonterminal):
            return frozenset((sym,))
        if sym in first:
            return first[sym]
        if sym in seen:
            return frozenset()
        out = frozenset().union(*(of(s, (*seen, sym)) for s in starts.get(sym, ())))
        if not seen:
            first[sym] = out
        return out

    for sym in list(starts):
        of(sym)
    return first


def _expected(chart, at: int, grammar: Grammar) -> frozenset[str]:
    """The terminals that can come at token `at` after the words before it (`chart`: nltk's Earley chart)."""
    from nltk.grammar import Nonterminal
    from nltk.parse.chart import LeafEdge

    first = _first_terminals(grammar)
    out: set[str] = set()
    for e in chart.edges():
        if e.end() == at and not isinstance(e, LeafEdge) and e.is_incomplete():
            sym = e.nextsym()
            out |= first.get(sym, set()) if isinstance(sym, Nonterminal) else {sym}
    return frozenset(out)


def _can_follow(before: str, expected: frozenset[str], grammar: Grammar) -> str:
    """'; after "go over" come words like "to"' (closed-class words, then the open classes by name)."""
    if not expected:
        return ""
    closed, kinds = [], []
    for w in sorted(expected, key=lambda w: (w not in _FIRST_SHOWN, _FIRST_SHOWN.index(w) if w in _FIRST_SHOWN
                                                                       else 0, w)):
        desc = _open_kind(w, grammar)
        if desc is not None:
            kinds.append(desc)
        else:
            closed.append(f'"{w}"')
    items = closed[:5] + (["..."] if len(closed) > 5 else []) + list(dict.fromkeys(kinds))
    parts = items[0] if len(items) == 1 else ", ".join(items[:-1]) + " or " + items[-1]
    return f'; after "{before}" can come {parts}'


@_per_grammar
def _word_tags(grammar: Grammar) -> dict[str, frozenset[str]]:
    """Every terminal of the grammar -> the tags its lexical rules give it."""
    out: dict[str, set[str]] = {}
    for p in grammar.pcfg.productions():
        if p.is_lexical():
            out.setdefault(p.rhs()[0], set()).add(grammar.tag_of.get(p.lhs().symbol(), ""))
    return {w: frozenset(t) for w, t in out.items()}


def _open_kind(word: str, grammar: Grammar) -> str | None:
    """How an open-class word is described ("an object name"), None for a closed-class word."""
    if word == NUMBER_TERMINAL:
        return "a number"
    kinds = dict(_OPEN_CLASSES)
    tags = _word_tags(grammar).get(word, frozenset())
    return kinds[min(tags)] if tags and all(t in kinds for t in tags) else None


def _nearby(terminals: list[str], words: list[str], at: int, expected: frozenset[str],
            grammar: Grammar) -> str | None:
    """An accepted instruction one small edit from the words at the failure point `at`: a
    determiner or preposition the grammar expects there inserted (with "the" after it when that
    parses too: "go to the left of the chair", not "... of chair"), or a determiner or
    preposition at `at` (or just before it) dropped ("touch all the boxes" -> "touch the
    boxes"). Describing words and nouns are never dropped (that would change what is meant).
    Only a suggestion (the user decides); None if no such edit parses."""
    tags = _word_tags(grammar)
    joining = lambda w: bool(tags.get(w)) and tags[w] <= _JOINING_TAGS  # noqa: E731
    closed = sorted((w for w in expected if joining(w)),
                    key=lambda w: (w not in _FIRST_SHOWN, _FIRST_SHOWN.index(w) if w in _FIRST_SHOWN else 0, w))
    edits: list[list[str]] = []  # the words inserted at `at`, or [] with a deletion below
    for w in closed[:5]:
        edits += [[w, "the"], [w]] if w != "the" else [[w]]
    candidates = [(terminals[:at] + ins + terminals[at:], words[:at] + ins + words[at:]) for ins in edits]
    for k in (at, at - 1):
        if 0 <= k < len(terminals) and len(terminals) > 2 and joining(terminals[k]):
            candidates.append((terminals[:k] + terminals[k + 1:], words[:k] + words[k + 1:]))
    give_up = time.perf_counter() + NEARBY_TIME_LIMIT
    for terms, shown in candidates:
        if time.perf_counter() > give_up:
            return None
        try:
            if _accepts(grammar, terms):
                return _shown(shown)
        except TimeoutError:
            return None
    return None


def _accepts(grammar: Grammar, terminals: list[str]) -> bool:
    """Whether the grammar parses `terminals` as a whole instruction (the parser's own chart)."""
    return bool(Chart(grammar.chart, terminals, max_time=CHART_TIME_LIMIT).roots(_START))


def _usage_hint(word: str, lex: Lexicon | None, before_failure: bool = False) -> str:
    """The lexicon's advice for a word that stands where the grammar cannot take it (or, with
    `before_failure`, that the failing word follows)."""
    return lex.usage_hint(word, before_failure) if lex is not None else ""


def grammar_tags(word: str, grammar: Grammar) -> set[str]:
    """The tags the grammar's lexical rules give `word`."""
    return set(_word_tags(grammar).get(word, ()))


# --------------------------------------------------------------------------- public API


def parse_scored(instruction: str, k: int = 5, lexicon: Lexicon | None = None) -> list[tuple[Phrase, float]]:
    """The k most probable parses with their log-probabilities (joint, words included), best first.

    Raises an InstructionError subclass for an empty, too long, out-of-scope,
    unknown-word or unparseable instruction.
    """
    if k < 1:
        raise ValueError(f"k must be at least 1, got {k}")
    lex = lexicon or load_lexicon()
    words, index = _prepare(instruction, lex)
    grammar = load_grammar(lex)
    terminals = [NUMBER_TERMINAL if is_number(t) else t for t in words]  # numbers: one open-class terminal
    skippable = frozenset(k for k, t in enumerate(words) if is_goal_free(t, lex))
    try:
        chart = Chart(grammar.chart, terminals, max_time=CHART_TIME_LIMIT, skippable=skippable)
    except TimeoutError:
        raise UnparseableError(f'"{" ".join(words)}" is too ambiguous to parse within '
                               f'{CHART_TIME_LIMIT:.0f} s: split it into shorter instructions') from None
    roots = chart.roots(_START)
    if not roots:  # a put verb with an object: carrying, whatever the place words (scope.py)
        if skippable:  # diagnosed without the goal-free words (they were skippable, not the problem)
            keep = [k for k in range(len(words)) if k not in skippable]
            words, index, terminals = [words[k] for k in keep], [index[k] for k in keep], [terminals[k] for k in keep]
            if not words:
                raise EmptyInstructionError(f'"{instruction.strip()}" gives no goal: say what the robot should do, '
                                            f'e.g. "go to the red box"')
        raise carrying_in_words(words, index, lex) or _diagnose(terminals, index, grammar, shown=words, lex=lex)
    # Helper symbols can map different derivations to one tree: search a little deeper, keep distinct trees.
    search = _KBest(chart, grammar.logprob, k + 2)
    derivations = heapq.nlargest(k + 2, (d for r in roots for d in search.best(r)), key=lambda x: x[0])
    out: list[tuple[Phrase, float]] = []
    seen: set[str] = set()
    refusal = None
    converted: dict[int, list] = {}  # the derivations keep every node alive while it is used
    for lp, node in derivations:
        (phrase,) = _to_items(node, grammar.tag_of, words, index, converted)
        key = phrase.bracketed()
        refused = out_of_scope_reading(phrase, lex)  # carrying, moving an object, a negated distance (scope.py)
        if refused is not None:
            refusal = refusal or refused
            continue
        if key not in seen:
            seen.add(key)
            out.append((phrase, lp))
        if len(out) == k:
            break
    if not out and refusal is not None:
        raise refusal
    return out


def parse(instruction: str, k: int = 5, lexicon: Lexicon | None = None) -> list[Phrase]:
    """The k most probable parse trees of `instruction` (root S), best first."""
    return [p for p, _ in parse_scored(instruction, k, lexicon)]
