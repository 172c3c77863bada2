"""Request forms fresh probes showed refused though their meaning is clear (issue 21, engineer rest2).

SPEC 9.4 lets the team add the learners' and everyday forms fresh probes show; each rule here is a
construction or a word class, never a sentence (docs/semantics.md, "rest2"):

- the support named by "pick up / take X from Y" counts as used (SPEC 9.6) when Y is a name word of
  the scene ("from the wood table", "from the woodtable"), and the answer picks up one object once,
  resting on what a noun phrase names alone (`picked_support`, used by the front end's name-word check);
- a material adjective of a name word ("the wooden table" where the scene has wood_table; "-en",
  "-len") is read as that name word, under the same check: the reading must use the object it
  names (`material_name_word`). "wooden" in a scene without such a name stays refused.

A form outside these rules is left as typed and refused as before (SPEC 9.5).
"""
from __future__ import annotations

import re

from drake_dcg.language.rewrite_log import working_words
from drake_dcg.language.word_classes import is_goal_free


def picked_support(grounding, world) -> set[str]:
    """The surface the one object the answer picks up rests on, when a noun phrase of the grounded
    parse names that surface alone: "the wood table" of "take the red cup off the wood table" is
    the support SPEC 9.6 counts as used though no constraint has it as its child. Empty unless the
    answer holds exactly one object once (a re-grasp or a second pick-up is another construction)."""
    holds = [c for c, _ in grounding.constraints if c.relation == "holding"]
    if len(holds) != 1 or holds[0].child not in world.names:
        return set()
    support = getattr(world.object(holds[0].child), "rests_on", None)
    if not support:
        return set()
    for pg in getattr(grounding, "phrases", None) or ():
        if pg.label == "NP" and {s.name for s, _ in pg.symbols if getattr(s, "kind", "object") == "object"} == {support}:
            return {support}
    return set()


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


# -- the normaliser's rules (run by language.register_forms.reword on its working words) ----------

_NEGATION_STARTS = (("do", "n't"), ("dont",), ("do", "not"), ("never",), ("not",))
# verbs that would move the object the robot was told to touch: negated right after the touch they
# are a caution about how to touch it, not a goal of their own
_DISTURB_VERBS = frozenset({"push", "knock", "move", "tip", "shove", "topple", "nudge", "roll"})
# what may follow "it" in the caution: a direction or an amount, nothing naming a place
_DISTURB_TAILS = (("over",), ("away",), ("down",), ("off",), ("very", "far"), ("too", "far"), ("far",),
                  ("much",), ("too", "much"), ("a", "lot"))
_BOUNDARY = frozenset({"and", "then", "but", "finally"})
_MANNER = frozenset({"careful", "carefully", "gently", "slowly"})
# verbs that move an object: with one in the instruction the caution is not read (left refused)
_OBJECT_MOVERS = frozenset({"pick", "take", "grab", "lift", "hold", "carry", "grasp", "put", "place", "set",
                            "stack", "lay", "drop", "leave", "keep", "bring", "fetch", "get", "shift"})


def reword(ws, lex, log) -> None:
    """Apply this module's normaliser rules to the working words `ws` (a normalize._Words) in place;
    `log` (a rewrite_log.RewriteLog) takes every reading (typed, read) and every skip (position, text)."""
    _touch_caution(ws, lex, log)
    _and_negated_touch(ws)


def _touch_caution(ws, lex, log) -> None:
    """"touch the red ball with your gripper, dont push it away", "touch the bottle, but careful,
    not push it over", "touch hammer w/ gripper, dont move it much": after a touch, a negated verb
    that would move "it" (the object touched), with at most a direction or amount after it and
    nothing else in its clause, is a caution about the touch: it adds no goal (ignored, reported).
    Only "it" after a touch of an object and with no verb that moves an object anywhere in the
    instruction; "don't push the box" (a named object) and "pick up the cup, don't knock it over"
    are left to the other rules (refused where nothing reads them)."""
    from drake_dcg.language.word_classes import verb_meaning as _meaning

    words = working_words(ws)
    if any(w in _OBJECT_MOVERS for w in words):
        return
    for i in range(1, len(words) - 2):
        neg = next((p for p in _NEGATION_STARTS if tuple(words[i:i + len(p)]) == p), None)
        if neg is None:
            continue
        v = i + len(neg)
        if v + 1 >= len(words) or words[v] not in _DISTURB_VERBS or words[v + 1] != "it":
            continue
        if not any(_meaning(lex, w) == "touch" for w in words[:i]):
            continue
        end = v + 2
        tail = next((t for t in _DISTURB_TAILS if tuple(words[end:end + len(t)]) == t), ())
        end += len(tail)
        if not (end == len(words) or words[end] in _BOUNDARY or ws.comma_at(end)
                or all(is_goal_free(w, lex) for w in words[end:])):  # "..., dont push it very far ji"
            continue
        a = i - 1 if words[i - 1] in ("and", "but") else i
        log.skip(ws.items[a][0], ws.typed(a, end))
        del ws.items[a:end]
        # "touch X, but careful, not push it over": the manner word stays (SPEC 9.4 reads it), the
        # "but" that joined only the caution goes with it
        if a >= 2 and words[a - 1] in _MANNER and words[a - 2] == "but":
            del ws.items[a - 2]
        return


_TOUCH_WORDS = frozenset({"touch", "hit", "bump", "knock", "tap", "contact"})


def _and_negated_touch(ws) -> None:
    """"put the blue block on the shelf and dont touch the yellow chair": after a verb that moves an
    object, "and" before a negated touch joins like "but" (SPEC 8.4), as "..., but don't touch X"
    and "..., dont touch X" already do; the clause splitter read it as a second place of the put.
    Nothing is dropped (the touched object is SPEC 9.6's negated-touch object)."""
    words = working_words(ws)
    for i in range(len(words) - 2, 0, -1):
        if words[i] != "and" or not any(w in _OBJECT_MOVERS for w in words[:i]):
            continue
        neg = next((p for p in _NEGATION_STARTS if tuple(words[i + 1:i + 1 + len(p)]) == p), None)
        v = i + 1 + len(neg) if neg is not None else len(words)
        # a pronoun may be the object moved ("pick up the cup and don't touch it"): left as typed
        if v + 1 < len(words) and words[v] in _TOUCH_WORDS and words[v + 1] not in ("it", "them", "this", "that"):
            ws.items[i] = (ws.items[i][0], "but")


# -- SPEC 9.6 for manipulation answers ------------------------------------------------------------

_NEGATED_TOUCH = re.compile(r"(?:\bdo n't|\bdon't|\bdont|\bdo not|\bnot|\bnever|\bwithout)\s+"
                            r"(?:touch|touching|hit|hitting|bump|bumping|knock|knocking)(?:\s+into)?\s+")


def negated_touch_phrase(instruction: str, phrase: str) -> bool:
    """The noun phrase `phrase` is the object of a negated touch in `instruction` ("pick up the cup
    and put it on the shelf, don't hit the chair", "move the block to the shelf without touching the
    cup"): its whole meaning is its object's implicit no-contact constraint (SPEC 9.6), so a
    manipulation answer uses it as every other answer does (inference.nothing_dropped)."""
    text = " ".join(instruction.lower().split())
    return re.search(_NEGATED_TOUCH.pattern + re.escape(" ".join(phrase.lower().split())) + r"(?![\w'])",
                     text) is not None
