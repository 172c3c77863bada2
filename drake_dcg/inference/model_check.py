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
    rp = space.get("relation_parents")
    if not isinstance(rp, Mapping) or not rp:
        raise ModelFormatError(f"{where}: field 'space.relation_parents' must name at least one relation "
                               f"(known: {', '.join(RELATION_PARENTS)})")
    for relation, parents in rp.items():
        if relation not in RELATION_PARENTS:
            raise ModelFormatError(f"{where}: field 'space.relation_parents': unknown relation '{relation}' "
                                   f"(known: {', '.join(RELATION_PARENTS)})")
        if not isinstance(parents, list) or not parents:
            raise ModelFormatError(f"{where}: field 'space.relation_parents.{relation}' must list its parents")
        for p in parents:
            if p not in RELATION_PARENTS[relation]:
                raise ModelFormatError(f"{where}: field 'space.relation_parents.{relation}': unknown parent "
                                       f"{p!r} (relation '{relation}' takes {', '.join(RELATION_PARENTS[relation])})")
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
