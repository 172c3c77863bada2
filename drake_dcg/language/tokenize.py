"""Split an instruction into lower-case word tokens (punctuation dropped).

Clitics are split the Penn Treebank way so the grammar can see them:
"robot's" -> robot 's, "don't" -> do n't.
"""
from __future__ import annotations

import re

import regex

# Decimal numbers, with a glued unit ("1.5", "0.75m", ".5m", "-1": SPEC 8.1), words of any script (so "rëd" or "蓝" reach the unknown-word check whole, rather than being
# split or silently dropped), clitics, and runs of other symbols ("&", an emoji); ordinary
# punctuation is dropped.
#
# This is what nltk's RegexpTokenizer(pattern) does (findall with the `regex` engine and nltk's
# flags), without importing nltk: its package import takes most of a second of `drake-dcg ground`.
_NUMBER = (r"(?:(?<![\w.])-(?=\.?\d))?"        # a sign, kept: "-1 m" is refused (SPEC 8.1), not read as 1 m
           r"(?:\d+\.\d+|(?<!\w)\.\d+)[^\W\d_]*"  # decimals, also without the leading 0: ".5 m" is 0.5 m
           r"|(?<![\w.])-\d+[^\W\d_]*")              # a negative integer ("-2m")
_TOKENIZER = regex.compile(_NUMBER + r"|[^\W_]+(?:[-'][^\W_]+)*|'[^\W_]+|[^\s\w\"'.,!?;:()\[\]{}\-]+",
                           regex.UNICODE | regex.MULTILINE | regex.DOTALL)
_QUOTES = str.maketrans({"\u2019": "'", "\u2018": "'", "\u02bc": "'", "`": "'", "\u2212": "-"})  # U+2212 minus
_CLITIC = re.compile(r"^(.+?)(n't|'s|'re|'ll|'ve|'m|'d)$")


def tokenize(instruction: str) -> list[str]:
    """Lower-case word tokens of `instruction`; punctuation is dropped."""
    out: list[str] = []
    for tok in _TOKENIZER.findall(instruction.lower().translate(_QUOTES)):
        m = _CLITIC.match(tok) if "'" in tok else None
        if m:
            out.extend(m.groups())
        else:
            out.append(tok)
    return out
