"""Request forms fresh probes showed refused though their meaning is clear (issue 21, engineer rest2).

SPEC 9.4 lets the team add the learners' and everyday forms fresh probes show; each rule here is a
construction or a word class, never a sentence (docs/semantics.md, "rest2"):

- the support named by "pick up / take X from Y" counts as used (SPEC 9.6) when Y is a name word of
  the scene ("from the wood table", "from the woodtable"): the grounding's one-object noun phrases
  are what the name-word check compares with (`single_object_phrases`, used by the front end).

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
