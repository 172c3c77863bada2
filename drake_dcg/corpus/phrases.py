"""Annotated phrase trees built by the generator, and the words it reads.

A `Node` is one constituent of a generated instruction with its true
grounding (NP -> objects, PP -> regions, VP/SBAR -> constraints). Flattening
it gives the tokens, the SPEC section 7 phrase annotations with token spans,
and the bracketed tree the parser should find (docs: notes/trees.md), so a
corpus can also test the parser.

`Words` gathers every word the generator uses from the lexicon (verbs by
meaning, prepositions by relation, -ing forms, size adjectives, robot parts),
so a user's lexicon extension reaches the corpus without code changes.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from drake_dcg.lexicon import Lexicon

# SPEC section 3 lists, used only where a lexicon file lacks the section.
_SPEC_VERBS = {
    "go": ["go", "move", "walk", "drive", "run", "navigate", "travel", "proceed", "head", "get", "come",
           "roll", "ride", "steer", "return"],
    "approach": ["approach", "visit", "reach", "find", "join"],
    "leave": ["leave", "exit", "depart", "vacate", "flee"],
    "touch": ["touch", "tap", "hit", "bump", "poke", "contact"],
    "face": ["face"],
    "stay_away": ["avoid"],
    "put": ["put", "place", "bring", "hold", "raise"],
}
_SPEC_PHRASAL = {"turn to": "face", "turn toward": "face", "look at": "face", "point at": "face",
                 "keep away from": "stay_away", "stay away from": "stay_away", "keep clear of": "stay_away"}
_SPEC_PREPS = {
    "to": (["TO"], "near"), "toward": (["IN"], "near"), "towards": (["IN"], "near"), "at": (["IN"], "near"),
    "near": (["IN"], "near"), "by": (["IN"], "near"), "beside": (["IN"], "near"),
    "next to": (["JJ", "TO"], "near"), "close to": (["RB", "TO"], "near"), "behind": (["IN"], "back"),
    "in front of": (["IN", "NN", "IN"], "front"), "to the left of": (["TO", "DT", "NN", "IN"], "left"),
    "to the right of": (["TO", "DT", "NN", "IN"], "right"), "to the front of": (["TO", "DT", "NN", "IN"], "front"),
    "to the back of": (["TO", "DT", "NN", "IN"], "back"), "the left of": (["DT", "NN", "IN"], "left"),
    "the right of": (["DT", "NN", "IN"], "right"), "the front of": (["DT", "NN", "IN"], "front"),
    "the back of": (["DT", "NN", "IN"], "back"), "away from": (["RB", "IN"], "away"),
    "far from": (["RB", "IN"], "away"), "clear of": (["JJ", "IN"], "away"),
}
_SPEC_SIZES = {
    "big": ("area", "max", "positive"), "large": ("area", "max", "positive"),
    "small": ("area", "min", "positive"), "little": ("area", "min", "positive"),
    "tall": ("height", "max", "positive"), "short": ("height", "min", "positive"),
    "bigger": ("area", "max", "comparative"), "smaller": ("area", "min", "comparative"),
    "taller": ("height", "max", "comparative"), "biggest": ("area", "max", "superlative"),
    "largest": ("area", "max", "superlative"), "smallest": ("area", "min", "superlative"),
    "tallest": ("height", "max", "superlative"), "nearest": ("distance", "min", "superlative"),
    "closest": ("distance", "min", "superlative"), "farthest": ("distance", "max", "superlative"),
    "furthest": ("distance", "max", "superlative"),
}
_SPEC_PARTS = {"gripper": ("gripper", "NN"), "hand": ("gripper", "NN"), "arm": ("gripper", "NN"),
               "base": ("base", "NN"), "robot": ("base", "NN"), "yourself": ("base", "PRP")}
# Region names of drake_dcg.symbols for the lexicon's preposition relations.
REGION_OF = {"near": "near", "left": "left", "right": "right", "front": "front", "back": "back",
             "away": "far", "far": "far"}
_DEGREE_TAG = {"positive": "JJ", "comparative": "JJR", "superlative": "JJS"}


@dataclass(frozen=True)
class Words:
    """The generator's vocabulary, read from a Lexicon."""

    type_words: dict[str, tuple[str, ...]]
    any_type: tuple[str, ...]
    colors: tuple[str, ...]
    verbs: dict[str, tuple[str, ...]]
    phrasal: dict[str, str]
    preps: dict[str, tuple[tuple[str, ...], str]]  # words -> (tags, region)
    sizes: dict[str, tuple[str, str, str]]  # word -> (property, direction, degree)
    parts: dict[str, tuple[str, str]]  # word -> (frame, tag)
    ing: dict[str, str]

    @staticmethod
    def from_lexicon(lex: Lexicon) -> "Words":
        raw = lex.raw
        verbs = {k: tuple(v) for k, v in (raw.get("verbs") or _SPEC_VERBS).items()}
        phrasal = dict(raw.get("phrasal_verbs") or _SPEC_PHRASAL)
        preps: dict[str, tuple[tuple[str, ...], str]] = {}
        for w, entry in (raw.get("prepositions") or {}).items():
            preps[w] = (tuple(entry["tags"]), REGION_OF.get(entry.get("relation", "near"), "near"))
        if not preps:
            preps = {w: (tuple(t), REGION_OF[r]) for w, (t, r) in _SPEC_PREPS.items()}
        sizes: dict[str, tuple[str, str, str]] = {}
        for w, entry in (raw.get("size_adjectives") or {}).items():
            sizes[w] = (entry["property"], entry["direction"], entry.get("degree", "positive"))
        if not sizes:
            sizes = dict(_SPEC_SIZES)
        parts = {w: (e["frame"], e.get("tag", "NN")) for w, e in (raw.get("robot_parts") or {}).items()}
        if not parts:
            parts = dict(_SPEC_PARTS)
        return Words(
            type_words={t.name: t.words for t in lex.types.values()},
            any_type=tuple(lex.any_type), colors=tuple(lex.colors), verbs=verbs, phrasal=phrasal,
            preps=preps, sizes=sizes, parts=parts, ing=dict(raw.get("ing_forms") or {}))

    def ing_form(self, verb: str) -> str:
        if verb in self.ing:
            return self.ing[verb]
        if verb.endswith("e") and not verb.endswith("ee"):
            return verb[:-1] + "ing"
        return verb + "ing"

    def preps_for(self, region: str, *, starts: tuple[str, ...] | None = None,
                  exclude_starts: tuple[str, ...] = ()) -> list[str]:
        """Prepositions naming a region; optionally only those starting with given words."""
        out = []
        for w, (_, r) in self.preps.items():
            first = w.split()[0]
            if r != region or first in exclude_starts:
                continue
            if starts is not None and first not in starts:
                continue
            out.append(w)
        return sorted(out)

    def prep_tokens(self, prep: str) -> list[tuple[str, str]]:
        tags, _ = self.preps[prep]
        return list(zip(prep.split(), tags))

    def size_tag(self, word: str) -> str:
        return _DEGREE_TAG[self.sizes[word][2]]

    def phrasal_for(self, meaning: str) -> list[str]:
        return sorted(p for p, m in self.phrasal.items() if m == meaning)

    def parts_for(self, frame: str) -> list[str]:
        return sorted(w for w, (f, _) in self.parts.items() if f == frame)


@dataclass
class Node:
    """A constituent: label, parts (a (word, tag) pair or a child Node) and its grounding.

    `kind` is "objects", "regions" or "constraints" (None: not annotated);
    `value` the grounding as JSON-ready data.
    """

    label: str
    parts: list[Any]
    kind: str | None = None
    value: list[Any] = field(default_factory=list)


def w(word: str, tag: str) -> tuple[str, str]:
    return (word, tag)


def flatten(root: Node) -> tuple[list[str], list[dict[str, Any]], str]:
    """Tokens, phrase annotations (in pre-order) and the bracketed tree of `root`."""
    tokens: list[str] = []
    annotations: list[dict[str, Any]] = []

    def visit(node: Node) -> str:
        start = len(tokens)
        slot = None
        if node.kind is not None:
            slot = len(annotations)
            annotations.append({})
        pieces = []
        for p in node.parts:
            if isinstance(p, Node):
                pieces.append(visit(p))
            else:
                word, tag = p
                tokens.append(word)
                pieces.append(f"({tag} {word})")
        if slot is not None:
            annotations[slot] = {"label": node.label, "span": [start, len(tokens)], node.kind: node.value}
        return f"({node.label} {' '.join(pieces)})"

    tree = visit(root)
    return tokens, annotations, tree
