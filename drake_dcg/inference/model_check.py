"""Load-time validation of a saved grounding model's metadata and weights.

A model folder that loads is trusted by inference: a renamed template gets no
weight, a vocabulary of integers matches no word, an empty relation space or
window list leaves nothing to ground to, an unknown parent names a frame no
relation has, integer weights truncate the factors. Each of these used to load
and then ground to nothing (or to the wrong referent) with exit 0; here each is
refused with the field named, before the model is built.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from drake_dcg import features as F
from drake_dcg.factors import METADATA_FILE, WEIGHTS_FILE, ModelFormatError
from drake_dcg.symbols import RELATION_PARENTS, REGION_RELATIONS, ROBOT_PARTS, WINDOWS

HYPERPARAMETERS = {"beam_width": 1, "k_parses": 1, "max_iter": 1}  # whole numbers, at least this


def check_saved_model(doc: Mapping[str, Any], arrays: Mapping[str, np.ndarray], folder: str | Path) -> None:
    """Raise ModelFormatError naming the field when DOC/ARRAYS cannot ground correctly."""
    where = Path(folder) / METADATA_FILE
    _check_hyperparameters(doc.get("hyperparameters"), where)
    config = _check_space(doc.get("space"), where)
    _check_strings(doc, "vocabulary", where)
    _check_strings(doc, "templates", where)
    for kind in F.KINDS:
        known = set(F.templates(kind, config))
        unknown = [t for t in doc["templates"][kind] if t not in known]
        if unknown:
            raise ModelFormatError(f"{where}: field 'templates.{kind}': '{unknown[0]}' is not a feature template "
                                   f"of this drake_dcg for the model's space (renamed or edited?); retrain")
        if not doc["templates"][kind]:
            raise ModelFormatError(f"{where}: field 'templates.{kind}' is empty")
    for name, W in arrays.items():
        if name.startswith("W_") and not np.issubdtype(W.dtype, np.floating):
            raise ModelFormatError(f"{Path(folder) / WEIGHTS_FILE}: {name} holds {W.dtype} numbers; weights are "
                                   f"floating point (float32 or float64)")


def _check_hyperparameters(hp: Any, where: Path) -> None:
    if not isinstance(hp, Mapping):
        raise ModelFormatError(f"{where}: field 'hyperparameters' must be an object")
    for name, low in HYPERPARAMETERS.items():
        value = hp.get(name, low if name == "max_iter" else None)
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise ModelFormatError(f"{where}: field 'hyperparameters.{name}' must be a whole number >= {low}, "
                                   f"got {value!r}")
    l2 = hp.get("l2")
    if isinstance(l2, bool) or not isinstance(l2, (int, float)) or not math.isfinite(l2) or l2 < 0:
        raise ModelFormatError(f"{where}: field 'hyperparameters.l2' must be a number >= 0, got {l2!r}")


def _check_space(space: Any, where: Path):
    from drake_dcg.inference.space import SpaceConfig

    if not isinstance(space, Mapping):
        raise ModelFormatError(f"{where}: field 'space' must be an object")
    from drake_dcg.inference.space import LEARNED_MANIPULATION

    known_parents = {**RELATION_PARENTS, **dict(LEARNED_MANIPULATION)}  # SPEC 9.8's holding(gripper, X)
    rp = space.get("relation_parents")
    if not isinstance(rp, Mapping) or not rp:
        raise ModelFormatError(f"{where}: field 'space.relation_parents' must name at least one relation "
                               f"(known: {', '.join(known_parents)})")
    for relation, parents in rp.items():
        if relation not in known_parents:
            raise ModelFormatError(f"{where}: field 'space.relation_parents': unknown relation '{relation}' "
                                   f"(known: {', '.join(known_parents)})")
        if not isinstance(parents, list) or not parents:
            raise ModelFormatError(f"{where}: field 'space.relation_parents.{relation}' must list its parents")
        for p in parents:
            if p not in known_parents[relation]:
                raise ModelFormatError(f"{where}: field 'space.relation_parents.{relation}': unknown parent "
                                       f"{p!r} (relation '{relation}' takes {', '.join(known_parents[relation])})")
    for fld, known, may_be_empty in (("region_relations", REGION_RELATIONS, False), ("windows", WINDOWS, False),
                                     ("robot_parts", ROBOT_PARTS, True)):
        values = space.get(fld)
        if not isinstance(values, list) or (not values and not may_be_empty):
            raise ModelFormatError(f"{where}: field 'space.{fld}' must be a non-empty list (of {', '.join(known)})")
        for v in values:
            if v not in known:
                raise ModelFormatError(f"{where}: field 'space.{fld}': unknown value {v!r} (known: {', '.join(known)})")
    return SpaceConfig.from_dict(space)


def _check_strings(doc: Mapping[str, Any], fld: str, where: Path) -> None:
    """vocabulary / templates: {NP: [str, ...], PP: [...], VP: [...]} without repeats."""
    value = doc.get(fld)
    if not isinstance(value, Mapping):
        raise ModelFormatError(f"{where}: field '{fld}' must be an object with {', '.join(F.KINDS)}")
    for kind in F.KINDS:
        items = value.get(kind)
        if not isinstance(items, list):
            raise ModelFormatError(f"{where}: field '{fld}.{kind}' must be a list of strings")
        bad = next((x for x in items if not isinstance(x, str)), None)
        if bad is not None:
            raise ModelFormatError(f"{where}: field '{fld}.{kind}' must hold strings, got {bad!r}")
        if len(set(items)) != len(items):
            repeated = next(x for x in items if items.count(x) > 1)
            raise ModelFormatError(f"{where}: field '{fld}.{kind}' repeats {repeated!r}")


# --------------------------------------------------------------------------- what a model learned

# SPEC 8.1's qualifier classes as the features name them ("none": a distance said without one)
_QUALIFIER_WORDS = {"at_most": "within", "at_least": "at least", "about": "about", "none": "2 m from"}


def meaning_features(lex) -> dict[str, dict[str, str]]:
    """{kind: {language feature: what it is, in words}} for every feature that carries a meaning
    the model must have learned from examples: word classes (colour, size, count, plural,
    pronoun, robot part), place relations, robot-relative and landmark places, distance
    qualifiers, verb meanings, negation and clauses. A feature the training data never showed
    has no weight, so the model grounds the phrase as if the words were not there."""
    from drake_dcg.language.bearing import SECTORS
    from drake_dcg.lexicon import VERB_MEANINGS

    def said(words) -> str:
        return f'("{words}")' if words else ""

    def pick(words, prefer: str = "") -> str:
        words = sorted(words, key=lambda w: (prefer not in w.split(), len(w), w))
        return words[0] if words else ""

    np_: dict[str, str] = {"color": f"colour words {said(pick(lex.colors))}",
                           "count": 'counts ("the two boxes")', "plural": 'plural nouns ("the boxes")',
                           "pron=*": 'pronouns ("it", "them")'}
    sizes: dict[str, list[str]] = {}
    for word, adj in lex.size_adjectives().items():
        sizes.setdefault(f"size={adj.property}:{adj.direction}", []).append(word)
    for f, words in sorted(sizes.items()):
        prop, direction = f[5:].split(":")
        np_[f] = f"size words for the {'most' if direction == 'max' else 'least'} {prop} " \
                 f"{said(', '.join(sorted(words, key=len)[:3]))}"
    for word in ("gripper", "base"):
        if lex.robot_part(word):
            np_[f"part={lex.robot_part(word)}"] = f"the robot's {word} named {said('your ' + word)}"
    classes = F.WordClasses(lex)
    pp: dict[str, str] = {}
    by_rel: dict[str, list[str]] = {}
    for prep in lex.prepositions():
        rel = classes.preposition(prep.words)
        if rel and rel != "with":
            by_rel.setdefault(rel, []).append(" ".join(prep.words))
    for rel, words in sorted(by_rel.items()):
        pp[f"prep={rel}"] = f"the place relation '{rel}' {said(pick(words, rel))}"
    from drake_dcg.language.bearing import bearings
    phrase_of: dict[str, list[str]] = {}
    for words, sector in bearings(lex).items():
        phrase_of.setdefault(sector, []).append(" ".join(words))
    for sector in SECTORS:
        pp[f"bearing={sector}"] = f"places around the robot {said(pick(phrase_of.get(sector, [sector])))}"
    pp["lmsup=min"], pp["lmsup=max"] = 'the object nearest a landmark', 'the object farthest from a landmark'
    for q, words in _QUALIFIER_WORDS.items():
        pp[f"dq={q}"] = f"stated distances {said(words + (' 1 m of' if q == 'at_most' else ' 1 m from' if q != 'none' else ''))}"
    vp: dict[str, str] = {}
    for meaning in VERB_MEANINGS:
        vp[f"v={meaning}"] = f"the verb meaning '{meaning}' {said(pick(lex.verbs(meaning), meaning))}"
    vp["neg"] = "negation (\"don't\")"
    vp["sbar=while"], vp["sbar=without"] = 'a "while" clause', 'a "without" clause'
    return {"NP": np_, "PP": pp, "VP": vp}


_CATALOGUES: dict[int, tuple[Any, dict]] = {}


def _catalogue(lex) -> dict[str, dict[str, str]]:
    """meaning_features(lex), built once per lexicon (grounding asks on every reading)."""
    hit = _CATALOGUES.get(id(lex))
    if hit is None or hit[0] is not lex:
        if len(_CATALOGUES) > 16:
            _CATALOGUES.clear()
        hit = _CATALOGUES[id(lex)] = (lex, meaning_features(lex))
    return hit[1]


def _learned(feature: str, seen) -> bool:
    if feature.endswith("=*"):
        return any(s.startswith(feature[:-1]) for s in seen)
    return feature in seen


def unlearned_meanings(vocab: Mapping[str, Any], lex) -> list[str]:
    """What of `meaning_features` the model's vocabulary (the features its training data showed)
    never holds, in words: training names these."""
    out = []
    for kind, feats in meaning_features(lex).items():
        seen = vocab[kind].index if kind in vocab else {}
        out += [what for f, what in feats.items() if not _learned(f, seen)]
    return out


def unlearned_in(infos, vocab: Mapping[str, Any], lex) -> list[tuple[str, str]]:
    """(phrase, what) for each meaning a parse's phrases use that the model never learned
    (grounding refuses such a reading rather than guess without it)."""
    catalogue = _catalogue(lex)
    out: list[tuple[str, str]] = []
    for info in infos:
        feats = catalogue.get(info.kind or "")
        if not feats or info.kind not in vocab:
            continue
        seen = vocab[info.kind].index
        for f in info.lang:
            key = "pron=*" if f.startswith("pron=") else f
            if key in feats and not _learned(key, seen) and (info.text, feats[key]) not in out:
                out.append((info.text, feats[key]))
    return out
