"""Request forms fresh probes showed refused though their meaning is clear (issue 21, engineer rest2).

SPEC 9.4 lets the team add the learners' and everyday forms fresh probes show; each rule here is a
construction or a word class, never a sentence (docs/semantics.md, "rest2"):

- the support named by "pick up / take X from Y" counts as used (SPEC 9.6) when Y is a name word of
  the scene ("from the wood table", "from the woodtable"): the grounding's one-object noun phrases
  are what the name-word check compares with (`single_object_phrases`, used by the front end);
- a material adjective of a name word ("the wooden table" where the scene has wood_table; "-en",
  "-len") is read as that name word, under the same check: the reading must use the object it
  names (`material_name_word`). "wooden" in a scene without such a name stays refused.

A form outside these rules is left as typed and refused as before (SPEC 9.5).
"""
from __future__ import annotations


def single_object_phrases(grounding) -> set[str]:
    """The scene objects that a noun phrase of the grounded parse names alone (one object symbol):
    "the wood table" of "take the red cup off the wood table" is the support SPEC 9.6 counts as
    used though no constraint has it as its child. A phrase that fits several objects adds none."""
    out: set[str] = set()
    for pg in getattr(grounding, "phrases", None) or ():
        if pg.label != "NP":
            continue
        objects = {s.name for s, _ in pg.symbols if getattr(s, "kind", "object") == "object"}
        if len(objects) == 1:
            out |= objects
    return out


# the endings that make a material's adjective of its noun ("wooden" of "wood", "woollen" of
# "wool", "golden" of "gold"): only these, only on a name word of the scene the lexicon lacks
_MATERIAL_ENDINGS = ("en", "len")


def material_name_word(word: str, names, lex) -> str | None:
    """The scene's name word that `word` is the material adjective of ("wooden" -> "wood" where the
    scene has wood_table), or None. The word is then read like the name word itself: the reading
    must use the object the name word names (the front end's name-word check, SPEC 9.5)."""
    word = word.lower()
    for ending in _MATERIAL_ENDINGS:
        base = word[: -len(ending)]
        if word.endswith(ending) and len(base) >= 3 and base in names and not lex.is_known(base):
            return base
    return None
