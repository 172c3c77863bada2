"""Grounding models: instructions and worlds to SPEC constraint sets.

`DCG` (the Distributed Correspondence Graph), `HybridG3DCG` and `G3` (the
paper's baselines) share one API: `fit(examples)`, `ground(instruction,
world)`, `save(folder)`, `load(folder)`; `load_model(folder)` picks the class
from the saved kind.
"""
from __future__ import annotations

from pathlib import Path

from drake_dcg.factors import ModelFormatError, read_metadata
from drake_dcg.inference.dcg import DCG
from drake_dcg.inference.errors import (AmbiguousReferenceError, ExampleFormatError, GroundingError,
                                        NoGoalError, NoReferentError, NotFittedError)
from drake_dcg.inference.examples import Example, PhraseAnnotation, load_examples, save_examples
from drake_dcg.inference.result import Grounding, PhraseGrounding
from drake_dcg.inference.space import SpaceConfig, SymbolSpace

__all__ = ["DCG", "HybridG3DCG", "G3", "load_model", "Grounding", "PhraseGrounding", "Example",
           "PhraseAnnotation", "load_examples", "save_examples", "SpaceConfig", "SymbolSpace",
           "GroundingError", "NoGoalError", "NoReferentError", "AmbiguousReferenceError", "ModelFormatError",
           "ExampleFormatError", "NotFittedError"]


_MODULES = {"dcg": ("drake_dcg.inference.dcg", "DCG"), "hybrid": ("drake_dcg.inference.hybrid", "HybridG3DCG"),
            "g3": ("drake_dcg.inference.g3", "G3")}


def _class(kind: str):
    """The model class of a saved kind, its module imported only then (a DCG never loads G3's)."""
    import importlib

    module, name = _MODULES[kind]
    return getattr(importlib.import_module(module), name)


def load_model(folder: str | Path, lexicon=None):
    """A saved grounding model of any kind (dcg, hybrid, g3); see DCG.load for `lexicon`."""
    kind = read_metadata(folder)["kind"]
    if kind not in _MODULES:
        raise ModelFormatError(f"{Path(folder) / 'model.json'}: unknown model kind '{kind}' "
                               f"(known: {', '.join(_MODULES)})")
    return _class(kind).load(folder, lexicon=lexicon)


def __getattr__(name: str):
    if name in ("HybridG3DCG", "G3"):
        return _class({"HybridG3DCG": "hybrid", "G3": "g3"}[name])
    raise AttributeError(name)
