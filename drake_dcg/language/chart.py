"""A packed chart over integer symbols: nltk's left-corner chart parser, compiled.

The parser used nltk's `LeftCornerChartParser` (nltk's LC_STRATEGY with an agenda)
directly. It is correct, but pays for generality on every edge: edges are objects
hashed through their Nonterminals, and each chart index is a tuple of method calls
per edge, so a 40-word instruction spent ~20 ms in bookkeeping, and importing nltk
(whose package `__init__` pulls in scipy.stats) took most of a `drake-dcg ground`
process. This module runs the *same algorithm* over integer symbols and productions:

- the same agenda (a stack, leaves pushed first to last), the same two inference
  rules (bottom-up predict-combine with nltk's left-corner filter, and the filtered
  single-edge fundamental rule), the same edge identity (production, dot, span) and
  the same child-pointer lists in the same order, so k-best extraction over it gives
  exactly nltk's answer, ties included (tests/test_chart.py checks it edge for edge
  against nltk's chart);
- productions that cannot take part in any parse of the sentence are left out of the
  prediction step: those with a symbol no word of the sentence can derive, and those
  unreachable from the start symbol through productions that can. Every edge they
  would add is dead (no complete parse uses it, and a dead edge only ever spawns dead
  edges), so the live part of the chart, and the order in which it is built, is
  unchanged; this keeps the chart in proportion to the constructions a sentence can
  use, not to the size of the grammar (which grows with every construction added).

The grammar is compiled once per grammar (`CompiledGrammar`); the per-sentence
pruning is cached by the set of pre-terminals the sentence's words have.
"""
from __future__ import annotations

import re
import time
from collections import OrderedDict
from typing import Iterable, Sequence

__all__ = ["CompiledGrammar", "Chart", "read_rhs"]

_RHS_TOKEN = re.compile(r'"[^"]*"|\S+')


def read_rhs(rhs: str) -> tuple[tuple[str, bool], ...]:
    """The symbols of a rule's right-hand side as nltk reads them: (name, is_terminal),
    a double-quoted item being a terminal (a word)."""
    out = []
    for tok in _RHS_TOKEN.findall(rhs):
        out.append((tok[1:-1], True) if tok.startswith('"') else (tok, False))
    return tuple(out)


class CompiledGrammar:
    """A PCFG's productions as integers, with nltk's indexes (first right-hand symbol,
    left corners, lexical coverage) precomputed.

    `rules` are (lhs, rhs, probability) in grammar order; a production listed twice is
    one production (as it is one edge in nltk's chart), with the last listing's
    probability (as in the parser's log-probability table).
    """

    def __init__(self, rules: Iterable[tuple[str, str, float]], start: str):
        sym_id: dict[tuple[str, bool], int] = {}
        self.names: list[str] = []
        self.terminal: list[bool] = []

        def sid(name: str, term: bool) -> int:
            key = (name, term)
            if key not in sym_id:
                sym_id[key] = len(self.names)
                self.names.append(name)
                self.terminal.append(term)
            return sym_id[key]

        prod_id: dict[tuple[int, tuple[int, ...]], int] = {}
        self.lhs: list[int] = []
        self.rhs: list[tuple[int, ...]] = []
        self.prob: list[float] = []
        for lhs, rhs, p in rules:
            key = (sid(lhs, False), tuple(sid(n, t) for n, t in read_rhs(rhs)))
            if not key[1]:
                raise ValueError(f"empty production {lhs} -> (the chart needs every production to cover a word)")
            if key in prod_id:
                self.prob[prod_id[key]] = p
                continue
            prod_id[key] = len(self.lhs)
            self.lhs.append(key[0])
            self.rhs.append(key[1])
            self.prob.append(p)
        self.start = sym_id.get((start, False), -1)
        self._index()

    # ------------------------------------------------------------------ tables (derived_cache)

    def tables(self) -> dict:
        """The grammar as JSON data: its symbols and productions, and the left-corner table (the
        one costly index; the others are rebuilt from the productions in a few milliseconds)."""
        sets: dict[frozenset[int], int] = {}  # many words begin the same categories: each set once
        words = [[w, sets.setdefault(c, len(sets))] for w, c in self.word_begins.items()]
        return {"names": self.names, "terminal": [int(t) for t in self.terminal], "lhs": self.lhs,
                "rhs": [list(r) for r in self.rhs], "prob": self.prob, "start": self.start,
                "begin_sets": [sorted(c) for c in sets], "word_begins": words}

    @classmethod
    def from_tables(cls, t: dict) -> "CompiledGrammar":
        """The grammar `tables()` gave (the same indexes, so the same charts)."""
        self = cls.__new__(cls)
        self.names = list(map(str, t["names"]))
        self.terminal = list(map(bool, t["terminal"]))
        self.lhs = list(map(int, t["lhs"]))
        self.rhs = list(map(tuple, t["rhs"]))
        self.prob = list(map(float, t["prob"]))
        self.start = int(t["start"])
        if not (len(self.terminal) == len(self.names) and len(self.lhs) == len(self.rhs) == len(self.prob)):
            raise ValueError("grammar tables of unequal lengths")
        sets = [frozenset(c) for c in t["begin_sets"]]
        self._index({int(w): sets[i] for w, i in t["word_begins"]})
        return self

    def _index(self, word_begins: dict[int, frozenset[int]] | None = None) -> None:
        """nltk's indexes over the productions (`word_begins`: the left-corner table, if known)."""
        self.longest = max((len(r) for r in self.rhs), default=0)
        self.word_id = {name: i for i, (name, term) in enumerate(zip(self.names, self.terminal)) if term}
        n_sym = len(self.names)
        # nltk's productions(rhs=X): productions by first right-hand symbol, in grammar order
        self.by_first: list[list[int]] = [[] for _ in range(n_sym)]
        for p, rhs in enumerate(self.rhs):
            self.by_first[rhs[0]].append(p)
        # the symbol after the dot once it has moved past position d (None: the edge completes)
        self.after = [rhs[1:] + (None,) for rhs in self.rhs]
        if word_begins is None:
            # nltk's left corners: the categories each word can begin (reflexive-transitive closure)
            direct: list[set[int]] = [set() for _ in range(n_sym)]
            for p, rhs in enumerate(self.rhs):
                if not self.terminal[rhs[0]]:
                    direct[self.lhs[p]].add(rhs[0])
            lc: list[set[int]] = []
            for s in range(n_sym):  # what s reaches through first symbols, itself included
                seen, todo = {s}, [s]
                while todo:
                    for x in direct[todo.pop()]:
                        if x not in seen:
                            seen.add(x)
                            todo.append(x)
                lc.append(seen)
            begins: dict[int, set[int]] = {}  # word -> categories it is a left corner of
            for p, rhs in enumerate(self.rhs):
                if self.terminal[rhs[0]]:
                    begins.setdefault(rhs[0], set()).add(self.lhs[p])
            # c is begun by w when one of w's categories is a left corner of c: the union, over w's
            # categories x, of the categories x is a left corner of (many words share one set)
            corner_of: list[set[int]] = [set() for _ in range(n_sym)]
            for c in range(n_sym):
                if not self.terminal[c]:
                    for x in lc[c]:
                        corner_of[x].add(c)
            by_cats: dict[frozenset[int], frozenset[int]] = {}
            word_begins = {}
            for w, cats in begins.items():
                key = frozenset(cats)
                got = by_cats.get(key)
                if got is None:
                    got = by_cats[key] = frozenset().union(*(corner_of[x] for x in key))
                word_begins[w] = got
        self.word_begins = word_begins
        # what the pruning needs: each production's distinct non-terminals, who uses each symbol
        self.needs = [frozenset(s for s in rhs if not self.terminal[s]) for rhs in self.rhs]
        self.used_by: list[list[int]] = [[] for _ in range(n_sym)]
        for p, needs in enumerate(self.needs):
            for s in needs:
                self.used_by[s].append(p)
        self.by_lhs: list[list[int]] = [[] for _ in range(n_sym)]
        for p, lhs in enumerate(self.lhs):
            self.by_lhs[lhs].append(p)
        lexical_of: dict[int, list[int]] = {}  # word -> the productions it appears in
        terminal = self.terminal
        for p, rhs in enumerate(self.rhs):
            for s in set(rhs):
                if terminal[s]:
                    lexical_of.setdefault(s, []).append(p)
        self.lexical_of: dict[int, tuple[int, ...]] = {w: tuple(ps) for w, ps in lexical_of.items()}
        self._live: OrderedDict[frozenset[int], list[tuple[int, ...]]] = OrderedDict()

    # ------------------------------------------------------------------ pruning

    def live_first(self, words: Sequence[int]) -> list[tuple[int, ...]]:
        """For each symbol, the productions starting with it that some parse of a sentence made of
        `words` could use (nltk's productions(rhs=X) minus the dead ones), cached by word set."""
        key = frozenset(words)
        got = self._live.get(key)
        if got is not None:
            self._live.move_to_end(key)
            return got
        live = self._live_productions(key)
        got = [tuple(p for p in prods if p in live) for prods in self.by_first]
        self._live[key] = got
        if len(self._live) > 512:
            self._live.popitem(last=False)
        return got

    def _live_productions(self, words: frozenset[int]) -> set[int]:
        """Productions whose every symbol derives part of the sentence and which the start symbol reaches."""
        missing = [len(n) for n in self.needs]
        ok_prod: set[int] = set()
        productive: set[int] = set()
        stack: list[int] = []
        for w in words:
            for p in self.lexical_of.get(w, ()):
                if all(s in words for s in self.rhs[p] if self.terminal[s]):
                    if missing[p] == 0 and p not in ok_prod:
                        ok_prod.add(p)
                        if self.lhs[p] not in productive:
                            productive.add(self.lhs[p])
                            stack.append(self.lhs[p])
        while stack:
            s = stack.pop()
            for p in self.used_by[s]:
                missing[p] -= 1
                if missing[p] == 0 and all(t in words for t in self.rhs[p] if self.terminal[t]):
                    ok_prod.add(p)
                    if self.lhs[p] not in productive:
                        productive.add(self.lhs[p])
                        stack.append(self.lhs[p])
        live: set[int] = set()
        if self.start not in productive:
            return live
        seen = {self.start}
        stack = [self.start]
        while stack:
            s = stack.pop()
            for p in self.by_lhs[s]:
                if p in ok_prod:
                    live.add(p)
                    for t in self.needs[p]:
                        if t not in seen:
                            seen.add(t)
                            stack.append(t)
        return live

    def uncovered(self, tokens: Sequence[str]) -> list[str]:
        """The tokens no production covers (nltk's check_coverage)."""
        return [t for t in tokens if t not in self.word_id or not self.lexical_of.get(self.word_id[t])]


class Chart:
    """The packed chart of one sentence (see the module docstring for the algorithm).

    Edges are integers in insertion order. Leaf edges (one per token, first) have
    `prod[e] == -1`; the others are (production, dot, start, end).
    """

    def __init__(self, grammar: CompiledGrammar, tokens: Sequence[str], max_time: float | None = None,
                 skippable: frozenset[int] = frozenset(), skip_logprob: float = -7.0):
        missing = grammar.uncovered([t for i, t in enumerate(tokens) if i not in skippable])
        if missing:  # nltk's message, word for word
            raise ValueError("Grammar does not cover some of the input words: %r." % ", ".join(f"{w!r}" for w in missing))
        self.grammar = grammar
        self.tokens = list(tokens)
        n = self.n = len(tokens)
        # a skippable word the grammar does not cover has no leaf of its own (-1): it is only skipped
        words = [grammar.word_id[t] if t in grammar.word_id and grammar.lexical_of.get(grammar.word_id[t]) else -1
                 for t in tokens]
        first = grammar.live_first([w for w in words if w >= 0])
        # nltk's left-corner filter: the categories the token at each position can begin (none at the end);
        # a position of skippable words also lets through what the next kept word can begin
        begins = [grammar.word_begins.get(w, frozenset()) for w in words] + [frozenset()]
        nxt_word = [(w,) for w in words] + [(-1,)]
        for i in range(n - 1, -1, -1):
            if i in skippable:
                begins[i] = begins[i] | begins[i + 1]
                nxt_word[i] = nxt_word[i] + nxt_word[i + 1]
        after, lhs_of, terminal, rhs_of = grammar.after, grammar.lhs, grammar.terminal, grammar.rhs

        self.prod: list[int] = []
        self.dot: list[int] = []
        self.start: list[int] = []
        self.end: list[int] = []
        self.sym: list[int] = []  # the left-hand side (a leaf: its word)
        self.cpls: list[dict[tuple[int, ...], bool]] = []
        index: dict[tuple[int, int, int], int] = {}
        incomplete_at: dict[tuple[int, int], list[int]] = {}  # (end, next symbol) -> edges
        complete_at: dict[tuple[int, int], list[int]] = {}  # (start, lhs) -> edges

        prod_l, dot_l, start_l, end_l, sym_l, cpls_l = self.prod, self.dot, self.start, self.end, self.sym, self.cpls
        span = max(n + 1, grammar.longest + 1)  # edge keys as one integer: (production, dot, start, end)

        def insert(p: int, d: int, s: int, e: int, new_cpls) -> None:
            """nltk's Chart.insert; an edge that is new or gains a child-pointer list goes on `new`."""
            key = ((p * span + d) * span + s) * span + e
            eid = index.get(key)
            if eid is None:
                eid = index[key] = len(prod_l)
                prod_l.append(p)
                dot_l.append(d)
                start_l.append(s)
                end_l.append(e)
                lhs = lhs_of[p]
                sym_l.append(lhs)
                cpls_l.append(dict.fromkeys(new_cpls, True))
                rhs = rhs_of[p]
                if d < len(rhs):
                    incomplete_at.setdefault((e, rhs[d]), []).append(eid)
                else:
                    complete_at.setdefault((s, lhs), []).append(eid)
                new.append(eid)
                return
            cp = cpls_l[eid]
            grew = False
            for c in new_cpls:
                if c not in cp:
                    cp[c] = True
                    grew = True
            if grew:
                new.append(eid)

        # LeafInitRule, and over a lattice: a word may also span the skippable words before it (and
        # the last kept word those after it), each skipped word costing `skip_logprob` (SPEC 9.4)
        self.leaf_pos: list[int] = []   # leaf edge -> the position of its word
        self.leaf_cost: list[float] = []
        last_kept = max((i for i in range(n) if i not in skippable), default=-1)
        for j, w in enumerate(words):
            if w < 0:
                continue
            first_start = j
            while first_start > 0 and first_start - 1 in skippable:
                first_start -= 1
            last_end = n if j == last_kept else j + 1
            ends = (j + 1,) if last_end == j + 1 else (j + 1, last_end)
            for i in range(j, first_start - 1, -1):
                for e in ends:
                    if j in skippable and (i < j or e > j + 1):
                        continue  # a skippable word kept as a word skips nothing itself
                    eid = len(prod_l)
                    prod_l.append(-1)
                    dot_l.append(0)
                    start_l.append(i)
                    end_l.append(e)
                    sym_l.append(w)
                    cpls_l.append({(): True})
                    complete_at.setdefault((i, w), []).append(eid)
                    self.leaf_pos.append(j)
                    self.leaf_cost.append(skip_logprob * ((j - i) + (e - j - 1)))
        self.n_leaves = len(prod_l)
        deadline = None if max_time is None else time.perf_counter() + max_time
        agenda = list(range(self.n_leaves - 1, -1, -1))
        pops = 0
        new: list[int] = []
        while agenda:
            pops += 1
            if deadline is not None and not pops & 63 and time.perf_counter() > deadline:
                raise TimeoutError(f"the chart exceeded its {max_time}s time limit")
            edge = agenda.pop()
            p = prod_l[edge]
            s, e = start_l[edge], end_l[edge]
            if p >= 0 and dot_l[edge] < len(rhs_of[p]):
                # fundamental rule, the edge incomplete: complete edges after it of its next symbol
                d = dot_l[edge]
                cp = cpls_l[edge]
                x = after[p][d]
                for right in complete_at.get((e, rhs_of[p][d]), ()):
                    e2 = end_l[right]
                    # nltk's _bottomup_filter: what the moved dot waits for can begin at the next token
                    if x is None or (x in nxt_word[e2] if terminal[x] else x in begins[e2]):
                        insert(p, d + 1, s, e2, [c + (right,) for c in cp])
            else:
                # bottom-up predict-combine (the filter looks at the token after the edge)
                sym = sym_l[edge]
                here = begins[e]
                for q in first[sym]:
                    x = after[q][0]
                    if x is None or (x in nxt_word[e] if terminal[x] else x in here):
                        insert(q, 1, s, e, ((edge,),))
                # fundamental rule, the edge complete: incomplete edges before it waiting for its symbol
                for left in incomplete_at.get((s, sym), ()):
                    q, d = prod_l[left], dot_l[left]
                    x = after[q][d]
                    if x is None or (x in nxt_word[e] if terminal[x] else x in here):
                        insert(q, d + 1, start_l[left], e, [c + (edge,) for c in cpls_l[left]])
            if new:
                agenda += new
                new.clear()
        self.edge_count = len(prod_l)

    # ------------------------------------------------------------------ reading

    def is_leaf(self, edge: int) -> bool:
        return self.prod[edge] < 0

    def child_pointer_lists(self, edge: int) -> list[tuple[int, ...]]:
        return list(self.cpls[edge])

    def roots(self, symbol: str) -> list[int]:
        """Complete edges of `symbol` over the whole sentence, in the order they were found."""
        g = self.grammar
        out = []
        for e in range(self.n_leaves, len(self.prod)):
            p = self.prod[e]
            if self.start[e] == 0 and self.end[e] == self.n and self.dot[e] == len(g.rhs[p]) \
                    and g.names[g.lhs[p]] == symbol and not g.terminal[g.lhs[p]]:
                out.append(e)
        return out

