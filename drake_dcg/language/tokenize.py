"""Split an instruction into lower-case word tokens (punctuation dropped).

Clitics are split the Penn Treebank way so the grammar can see them:
"robot's" -> robot 's, "don't" -> do n't.
"""
from __future__ import annotations

import functools
import re

# Decimal numbers, with a glued unit ("1.5", "0.75m", ".5m", "-1": SPEC 8.1; "1,5 m" whole, which
# normalize.check_numbers refuses naming the comma), words of any script (so "rëd" or "蓝" reach the unknown-word check whole, rather than being
# split or silently dropped), clitics, and runs of other symbols ("&", an emoji); ordinary
# punctuation is dropped.
#
# This is what nltk's RegexpTokenizer(pattern) does (findall with the `regex` engine and nltk's
# flags), without importing nltk: its package import takes most of a second of `drake-dcg ground`.
_NUMBER = (r"(?:(?<![\w.])-(?=\.?\d))?"        # a sign, kept: "-1 m" is refused (SPEC 8.1), not read as 1 m
           r"(?:\d+\.\d+|(?<!\w)\.\d+)[^\W\d_]*"  # decimals, also without the leading 0: ".5 m" is 0.5 m
           r"|(?<![\w.])-\d+[^\W\d_]*"               # a negative integer ("-2m")
           r"|(?<![\w.,])-?\d+(?:,\d+)+[^\W\d_]*")  # a comma inside a number ("1,5 m"), kept whole to be refused
_PATTERN = _NUMBER + r"|[^\W_]+(?:[-'][^\W_]+)*|'[^\W_]+|[^\s\w\"'.,!?;:()\[\]{}\-]+"
# On printable ASCII the two engines' classes (\d, \w, \s) are the same sets, so Python's `re`
# gives the same tokens; `regex` (whose import is a tenth of a `drake-dcg ground` start-up) is
# imported for any other text. tests/test_parser.py checks the two agree on ASCII.
_ASCII_TOKENIZER = re.compile(_PATTERN, re.UNICODE | re.MULTILINE | re.DOTALL)
_PLAIN = re.compile(r"[ -~\t\n\r]*")


@functools.lru_cache(maxsize=1)
def _unicode_tokenizer():
    import regex

    return regex.compile(_PATTERN, regex.UNICODE | regex.MULTILINE | regex.DOTALL)


_QUOTES = str.maketrans({"\u2019": "'", "\u2018": "'", "\u02bc": "'", "`": "'", "\u2212": "-"})  # U+2212 minus
_SPACED_SIGN = re.compile(r"(?<![\w.])(?<!\d )-\s+(?=\.?\d)")  # not a range "1 - 2"
_CLITIC = re.compile(r"^(.+?)(n't|'s|'re|'ll|'ve|'m|'d)$")


def tokenize(instruction: str) -> list[str]:
    """Lower-case word tokens of `instruction`; punctuation is dropped."""
    out: list[str] = []
    text = _SPACED_SIGN.sub("-", instruction.lower().translate(_QUOTES))  # "- 1 m" is "-1 m", not "1 m"
    engine = _ASCII_TOKENIZER if _PLAIN.fullmatch(text) else _unicode_tokenizer()
    for tok in engine.findall(text):
        m = _CLITIC.match(tok) if "'" in tok else None
        if m:
            out.extend(m.groups())
        else:
            out.append(tok)
    return out
