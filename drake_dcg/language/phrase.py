"""The phrase tree the grounding model walks (Penn Treebank labels).

A `Phrase` is one constituent: its label (S, VP, NP, PP, SBAR, ...), the
tokens directly under it (its own words, with tags and positions; a
multi-word preposition such as "in front of" is several tokens of one PP),
and its child phrases. Pre-terminals are not phrases: `(NP (DT the) (NN box))`
is one Phrase labelled NP with two tokens and no children.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator


@dataclass(frozen=True)
class Token:
    word: str
    tag: str
    index: int  # position in the tokenised instruction, from 0


@dataclass(frozen=True)
class Phrase:
    label: str
    tokens: tuple[Token, ...] = ()
    children: tuple["Phrase", ...] = ()
    # Order of tokens and children as they appear, for printing: a tuple of
    # ("t", i) / ("c", i) items; empty means tokens first, then children.
    order: tuple[tuple[str, int], ...] = ()

    @property
    def words(self) -> tuple[str, ...]:
        return tuple(t.word for t in self.tokens)

    @property
    def tags(self) -> tuple[str, ...]:
        return tuple(t.tag for t in self.tokens)

    @property
    def span(self) -> tuple[int, int]:
        """(first, last + 1) token index covered by this phrase and its children."""
        idx = [t.index for t in self.leaves()]
        return (min(idx), max(idx) + 1) if idx else (0, 0)

    def leaves(self) -> list[Token]:
        out = list(self.tokens)
        for c in self.children:
            out.extend(c.leaves())
        return sorted(out, key=lambda t: t.index)

    def text(self) -> str:
        """The words this phrase covers, each once: a verb the structure layer shares between
        conjoined places ("go to X and to Y" as "go to X" and "go to Y") is one word of the
        sentence, not "go go to X and to Y" (issue 23, second hunt 15)."""
        seen: set[int] = set()
        words = []
        for t in self.leaves():
            if t.index not in seen:
                seen.add(t.index)
                words.append(t.word)
        return " ".join(words)

    def walk(self) -> Iterator["Phrase"]:
        """This phrase and all below it, children before parents (bottom-up)."""
        for c in self.children:
            yield from c.walk()
        yield self

    def bracketed(self) -> str:
        """Penn Treebank bracketing, e.g. (S (VP (VB go) (PP (TO to) (NP (DT the) (NN box)))))."""
        order = self.order or tuple([("t", i) for i in range(len(self.tokens))] +
                                    [("c", i) for i in range(len(self.children))])
        parts = []
        for kind, i in order:
            if kind == "t":
                parts.append(f"({self.tokens[i].tag} {self.tokens[i].word})")
            else:
                parts.append(self.children[i].bracketed())
        return f"({self.label} {' '.join(parts)})"
