"""Generated pre-terminals for the grammar's round-2 word classes (one per word and tag).

The distance, bearing and introduction rules (distance.py, bearing.py) name their words
through one of these, so each (word, tag) gets one pre-terminal symbol and one lexical rule.
"""
from __future__ import annotations


class Preterminals:
    def __init__(self, prefix: str, quote):
        self.prefix, self.quote = prefix, quote
        self.rules: list[tuple[str, str, float]] = []
        self.tag_of: dict[str, str] = {}
        self._of: dict[tuple[str, str], str] = {}

    def __call__(self, word: str, tag: str) -> str:
        """The pre-terminal symbol of `word` with `tag` (its lexical rule added once)."""
        key = (word, tag)
        if key not in self._of:
            name = f"{self.prefix}{len(self._of)}"
            self._of[key] = name
            self.tag_of[name] = tag
            self.rules.append((name, self.quote(word), 1.0))
        return self._of[key]
